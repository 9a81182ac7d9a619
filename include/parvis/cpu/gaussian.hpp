#pragma once
// CPU bodies of the separable Gaussian and the threshold, on row ranges of host views.
//
// Every output pixel is the float sum ((0 + w_0 v_0) + w_1 v_1) + ... over the taps inside the
// image, in increasing tap order, exactly as kernels/gaussian.cl sums it, so both backends agree to
// the bit. The loops run tap by tap over a whole row, which keeps each pixel's order and lets the
// compiler vectorise across pixels.

#include <algorithm>
#include <cstdint>

#include "parvis/host_view.hpp"

namespace parvis::cpu {

// Rows [y0, y1) of the horizontal pass: `in` (T = std::uint8_t or float) -> `out` (f32).
template <typename T>
void gaussian_rows_horizontal(const ConstHostView& in, const float* weights, int radius, const HostView& out, int y0,
                              int y1) {
  const int w = in.width;
  for (int y = y0; y < y1; ++y) {
    const T* __restrict src = in.row_as<const T>(y);
    float* __restrict dst = out.row_as<float>(y);
    std::fill(dst, dst + w, 0.0f);
    for (int k = 0; k <= 2 * radius; ++k) {
      const int shift = k - radius;
      const float weight = weights[k];
      const int first = std::max(0, -shift);
      const int end = std::min(w, w - shift);
      for (int x = first; x < end; ++x) dst[x] = dst[x] + weight * static_cast<float>(src[x + shift]);
    }
  }
}

// Rows [y0, y1) of the vertical pass: `in` (f32, the horizontal result) -> `out` (f32).
inline void gaussian_rows_vertical(const ConstHostView& in, const float* weights, int radius, const HostView& out,
                                   int y0, int y1) {
  const int w = in.width;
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

inline void threshold_rows(const ConstHostView& in, float value, const HostView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y) {
    const float* src = in.row_as<const float>(y);
    std::uint8_t* dst = out.row(y);
    for (int x = 0; x < in.width; ++x) dst[x] = src[x] >= value ? 255 : 0;
  }
}

}  // namespace parvis::cpu
