#pragma once
// CPU bodies of the separable Gaussian and the threshold, on row ranges of host views.
//
// Every output pixel is the float sum ((0 + w_0 v_0) + w_1 v_1) + ... over the taps inside the
// image, in increasing tap order, exactly as kernels/gaussian.cl sums it, so both backends agree to
// the bit. The portable loops run tap by tap over a whole row, which keeps each pixel's order and
// lets the compiler vectorise across pixels. On x86-64 CPUs with AVX2 (checked at run time) the
// pixels whose taps are all inside the image instead keep 32 sums in registers across all taps, so
// a tap costs one load per 8 pixels rather than a load, a load and a store of the sums; each lane
// adds the same products in the same order (a separate multiply and add, never a fused one), so
// the bits do not change.

#include <algorithm>
#include <cstdint>

#include "parvis/host_view.hpp"

#include "parvis/cpu/simd.hpp"
#ifdef PARVIS_X86_AVX2
#define PARVIS_GAUSSIAN_AVX2 1
#endif

namespace parvis::cpu {

#ifdef PARVIS_GAUSSIAN_AVX2
// Eight consecutive inputs as floats.
__attribute__((target("avx2"))) inline __m256 gaussian_load8_avx2(const float* p) {
  return _mm256_loadu_ps(p);
}
__attribute__((target("avx2"))) inline __m256 gaussian_load8_avx2(const std::uint8_t* p) {
  return _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}

// Horizontal pass over pixels [x0, x1) of one row, every tap of which lies inside the row; returns
// the first pixel it did not do (the caller finishes the rest with the scalar loop).
template <typename T>
__attribute__((target("avx2"))) int gaussian_span_horizontal_avx2(const T* src, const float* weights, int radius,
                                                                  float* dst, int x0, int x1) {
  const int taps = 2 * radius + 1;
  int x = x0;
  for (; x + 32 <= x1; x += 32) {
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    const T* p = src + x - radius;
    for (int k = 0; k < taps; ++k, ++p) {
      const __m256 wk = _mm256_set1_ps(weights[k]);
      a0 = _mm256_add_ps(a0, _mm256_mul_ps(wk, gaussian_load8_avx2(p)));
      a1 = _mm256_add_ps(a1, _mm256_mul_ps(wk, gaussian_load8_avx2(p + 8)));
      a2 = _mm256_add_ps(a2, _mm256_mul_ps(wk, gaussian_load8_avx2(p + 16)));
      a3 = _mm256_add_ps(a3, _mm256_mul_ps(wk, gaussian_load8_avx2(p + 24)));
    }
    _mm256_storeu_ps(dst + x, a0);
    _mm256_storeu_ps(dst + x + 8, a1);
    _mm256_storeu_ps(dst + x + 16, a2);
    _mm256_storeu_ps(dst + x + 24, a3);
  }
  for (; x + 8 <= x1; x += 8) {
    __m256 a = _mm256_setzero_ps();
    const T* p = src + x - radius;
    for (int k = 0; k < taps; ++k, ++p)
      a = _mm256_add_ps(a, _mm256_mul_ps(_mm256_set1_ps(weights[k]), gaussian_load8_avx2(p)));
    _mm256_storeu_ps(dst + x, a);
  }
  return x;
}

// Horizontal pass over the few pixels [x0, x1) near a row's ends (x1 - x0 <= 40, radius <= 32) through
// a zero-padded float copy of their taps, so that they too take vector steps instead of a chain of
// scalar adds each. A tap outside the row then adds w * 0 = +0 (finite weights), which leaves a sum
// unchanged: a sum that starts at +0 never becomes -0 (x + y is -0 only when both are), and
// x + (+0) = x for every other x, NaN included. So the bits equal those of the sum that skips it.
template <typename T>
__attribute__((target("avx2"))) void gaussian_edge_horizontal_avx2(const T* src, int w, const float* weights,
                                                                   int radius, float* dst, int x0, int x1) {
  alignas(32) float padded[40 + 2 * 32];
  alignas(32) float sums[40];
  const int n8 = (x1 - x0 + 7) / 8 * 8;
  for (int i = 0; i < n8 + 2 * radius; ++i) {
    const int sx = x0 - radius + i;
    padded[i] = sx >= 0 && sx < w ? static_cast<float>(src[sx]) : 0.0f;
  }
  gaussian_span_horizontal_avx2<float>(padded + radius, weights, radius, sums, 0, n8);
  for (int x = x0; x < x1; ++x) dst[x] = sums[x - x0];
}

// Vertical pass over pixels [0, w) of one output row from `count` source rows (the taps inside the
// image, in tap order) with their weights; returns the first pixel it did not do.
__attribute__((target("avx2"))) inline int gaussian_span_vertical_avx2(const float* const* rows, const float* weights,
                                                                       int count, float* dst, int w) {
  int x = 0;
  for (; x + 32 <= w; x += 32) {
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (int k = 0; k < count; ++k) {
      const __m256 wk = _mm256_set1_ps(weights[k]);
      const float* p = rows[k] + x;
      a0 = _mm256_add_ps(a0, _mm256_mul_ps(wk, _mm256_loadu_ps(p)));
      a1 = _mm256_add_ps(a1, _mm256_mul_ps(wk, _mm256_loadu_ps(p + 8)));
      a2 = _mm256_add_ps(a2, _mm256_mul_ps(wk, _mm256_loadu_ps(p + 16)));
      a3 = _mm256_add_ps(a3, _mm256_mul_ps(wk, _mm256_loadu_ps(p + 24)));
    }
    _mm256_storeu_ps(dst + x, a0);
    _mm256_storeu_ps(dst + x + 8, a1);
    _mm256_storeu_ps(dst + x + 16, a2);
    _mm256_storeu_ps(dst + x + 24, a3);
  }
  for (; x + 8 <= w; x += 8) {
    __m256 a = _mm256_setzero_ps();
    for (int k = 0; k < count; ++k)
      a = _mm256_add_ps(a, _mm256_mul_ps(_mm256_set1_ps(weights[k]), _mm256_loadu_ps(rows[k] + x)));
    _mm256_storeu_ps(dst + x, a);
  }
  return x;
}
#endif

// One horizontal output pixel, summing only the taps inside the row (for the borders and leftovers).
template <typename T>
inline float gaussian_pixel_horizontal(const T* src, const float* weights, int radius, int w, int x) {
  // Taps k with 0 <= x + k - radius < w, in increasing order.
  const int k0 = std::max(0, radius - x), k1 = std::min(2 * radius, w - 1 - x + radius);
  float sum = 0.0f;
  for (int k = k0; k <= k1; ++k) sum = sum + weights[k] * static_cast<float>(src[x + k - radius]);
  return sum;
}

// One row of the horizontal pass: `w` inputs (T = std::uint8_t or float) -> `w` floats.
template <typename T>
void gaussian_row_horizontal(const T* __restrict src, int w, const float* weights, int radius, float* __restrict dst) {
#ifdef PARVIS_GAUSSIAN_AVX2
  if (cpu_has_avx2()) {
    // Pixels [radius, w - radius) have every tap inside the row.
    const int inner0 = std::min(radius, w), inner1 = std::max(inner0, w - radius);
    const int done = gaussian_span_horizontal_avx2<T>(src, weights, radius, dst, inner0, inner1);
    if (radius <= 32 && w - done <= 40) {  // done >= inner0, so the right part also has at most 40
      gaussian_edge_horizontal_avx2<T>(src, w, weights, radius, dst, 0, inner0);
      gaussian_edge_horizontal_avx2<T>(src, w, weights, radius, dst, done, w);
      return;
    }
    for (int x = 0; x < inner0; ++x) dst[x] = gaussian_pixel_horizontal(src, weights, radius, w, x);
    for (int x = done; x < w; ++x) dst[x] = gaussian_pixel_horizontal(src, weights, radius, w, x);
    return;
  }
#endif
  std::fill(dst, dst + w, 0.0f);
  for (int k = 0; k <= 2 * radius; ++k) {
    const int shift = k - radius;
    const float weight = weights[k];
    const int first = std::max(0, -shift);
    const int end = std::min(w, w - shift);
    for (int x = first; x < end; ++x) dst[x] = dst[x] + weight * static_cast<float>(src[x + shift]);
  }
}

// One row of the vertical pass from the `count` source rows inside the image (in tap order) and
// their weights.
inline void gaussian_row_vertical(const float* const* rows, const float* weights, int count, int w,
                                  float* __restrict dst) {
  int x = 0;
#ifdef PARVIS_GAUSSIAN_AVX2
  if (cpu_has_avx2()) {
    for (x = gaussian_span_vertical_avx2(rows, weights, count, dst, w); x < w; ++x) {
      float sum = 0.0f;
      for (int k = 0; k < count; ++k) sum = sum + weights[k] * rows[k][x];
      dst[x] = sum;
    }
    return;
  }
#endif
  std::fill(dst, dst + w, 0.0f);
  for (int k = 0; k < count; ++k) {
    const float* __restrict src = rows[k];
    const float weight = weights[k];
    for (x = 0; x < w; ++x) dst[x] = dst[x] + weight * src[x];
  }
}

// Rows [y0, y1) of the horizontal pass: `in` (T = std::uint8_t or float) -> `out` (f32).
template <typename T>
void gaussian_rows_horizontal(const ConstHostView& in, const float* weights, int radius, const HostView& out, int y0,
                              int y1) {
  for (int y = y0; y < y1; ++y)
    gaussian_row_horizontal<T>(in.row_as<const T>(y), in.width, weights, radius, out.row_as<float>(y));
}

// The one-pass body below keeps the source rows of an output row on the stack; wider vertical
// kernels take the two-pass one.
constexpr int max_fused_radius = 32;

// The source rows of output row y inside an image of `height` rows, in tap order, with their
// weights; returns how many. `row(sy)` gives row sy.
template <typename RowOf>
int gaussian_vertical_taps(int y, int height, const float* weights, int radius, const RowOf& row, const float** rows,
                           float* row_weights) {
  int count = 0;
  for (int k = 0; k <= 2 * radius; ++k) {
    const int sy = y + k - radius;
    if (sy < 0 || sy >= height) continue;
    rows[count] = row(sy);
    row_weights[count++] = weights[k];
  }
  return count;
}

// Rows [y0, y1) of the vertical pass: `in` (f32, the horizontal result) -> `out` (f32).
inline void gaussian_rows_vertical(const ConstHostView& in, const float* weights, int radius, const HostView& out,
                                   int y0, int y1) {
  const int w = in.width;
  if (radius <= max_fused_radius) {
    const float* rows[2 * max_fused_radius + 1];
    float row_weights[2 * max_fused_radius + 1];
    const auto row = [&](int sy) { return in.row_as<const float>(sy); };
    for (int y = y0; y < y1; ++y) {
      const int count = gaussian_vertical_taps(y, in.height, weights, radius, row, rows, row_weights);
      gaussian_row_vertical(rows, row_weights, count, w, out.row_as<float>(y));
    }
    return;
  }
  for (int y = y0; y < y1; ++y) {
    float* __restrict dst = out.row_as<float>(y);
    std::fill(dst, dst + w, 0.0f);
    for (int k = 0; k <= 2 * radius; ++k) {
      const int sy = y + k - radius;
      if (sy < 0 || sy >= in.height) continue;
      const float* __restrict src = in.row_as<const float>(sy);
      const float weight = weights[k];
      for (int x = 0; x < w; ++x) dst[x] = dst[x] + weight * src[x];
    }
  }
}

// Ring rows are a whole number of 64-byte lines long, so that rows do not share cache lines.
inline std::size_t gaussian_ring_stride(int width) {
  return (static_cast<std::size_t>(width) + 15) / 16 * 16;
}

// Floats of scratch gaussian_rows_separable() needs: a ring of 2 * radius_y + 1 horizontal rows and
// one zero-padded float copy of an input row.
inline std::size_t gaussian_scratch_floats(int width, int radius_x, int radius_y) {
  return static_cast<std::size_t>(2 * radius_y + 1) * gaussian_ring_stride(width) +
         gaussian_ring_stride(width + 2 * radius_x + 8);
}

// Both passes for output rows [y0, y1) (radius_y <= max_fused_radius): each horizontal row is
// computed into a ring of rows in `scratch` (gaussian_scratch_floats() floats) just before the first
// output row that needs it, so the intermediate stays in cache instead of making a round trip
// through memory. The rows a neighbouring range also needs are computed by both, into their own
// rings. With AVX2 each input row is first copied as floats between radius_x zeros, so that every
// pixel takes the vector loop without a conversion per tap; a tap outside the row then adds
// w * 0 = +0, which leaves a sum unchanged (a sum that starts at +0 never becomes -0, and
// x + (+0) = x otherwise, NaN included), so the bits are those of the two passes above.
template <typename T>
void gaussian_rows_separable(const ConstHostView& in, const float* weights_x, int radius_x, const float* weights_y,
                             int radius_y, const HostView& out, int y0, int y1, float* scratch) {
  const int w = in.width, h = in.height, slots = 2 * radius_y + 1;
  const std::size_t stride = gaussian_ring_stride(w);
  float* const ring = scratch;
  float* const padded = scratch + static_cast<std::size_t>(slots) * stride;
  const auto horizontal = [&](int sy, float* dst) {
    const T* src = in.row_as<const T>(sy);
#ifdef PARVIS_GAUSSIAN_AVX2
    if (cpu_has_avx2()) {
      const int n8 = (w + 7) / 8 * 8;
      std::fill(padded, padded + radius_x, 0.0f);
      for (int x = 0; x < w; ++x) padded[radius_x + x] = static_cast<float>(src[x]);
      std::fill(padded + radius_x + w, padded + n8 + 2 * radius_x, 0.0f);
      // Ring rows are at least n8 floats long, so the last step may write past the row's end.
      gaussian_span_horizontal_avx2<float>(padded + radius_x, weights_x, radius_x, dst, 0, n8);
      return;
    }
#endif
    gaussian_row_horizontal<T>(src, w, weights_x, radius_x, dst);
  };
  const auto slot = [&](int sy) { return ring + static_cast<std::size_t>(sy % slots) * stride; };
  const float* rows[2 * max_fused_radius + 1];
  float row_weights[2 * max_fused_radius + 1];
  int next = std::max(0, y0 - radius_y);  // the first horizontal row not yet in the ring
  for (int y = y0; y < y1; ++y) {
    // The ring holds rows [next - slots, next), which covers y - radius_y .. y + radius_y.
    for (const int last = std::min(h - 1, y + radius_y); next <= last; ++next) horizontal(next, slot(next));
    const int count = gaussian_vertical_taps(
        y, h, weights_y, radius_y, [&](int sy) { return static_cast<const float*>(slot(sy)); }, rows, row_weights);
    gaussian_row_vertical(rows, row_weights, count, w, out.row_as<float>(y));
  }
}

inline void threshold_rows(const ConstHostView& in, float value, const HostView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y) {
    const float* src = in.row_as<const float>(y);
    std::uint8_t* dst = out.row(y);
    for (int x = 0; x < in.width; ++x) dst[x] = src[x] >= value ? 255 : 0;
  }
}

}  // namespace parvis::cpu
