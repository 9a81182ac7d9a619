#pragma once
// CPU body of registration (SPEC section 1): the per-pixel tables, then per frame two passes over
// row ranges of host memory, each usable alone:
//   map_rows      depth rows:  sample, measurement test, undistorted depth, point cloud, colour
//                              position and index; without the filter also the registered colour
//                              and class mask, with it those of the pixels without a position;
//   zbuffer_band  colour rows: the minimum of this frame's windows in a cache-sized buffer of the
//                              band's rows, then the resolve (occlusion test, colour, class) of
//                              the depth pixels whose y_c lies in the band. A band of colour rows
//                              belongs to one thread and every depth pixel is resolved by exactly
//                              one band, so nothing needs atomics and nothing races.
// Every float expression is the SPEC's, in its order; the library compiles without contraction.

#include <algorithm>
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include "parvis/cpu/simd.hpp"
#ifdef PARVIS_X86_AVX2
#define PARVIS_REGISTRATION_AVX2 1
#else
#define PARVIS_REGISTRATION_AVX2 0
#endif
#include <cstring>
#include <limits>

#include "parvis/camera_model.hpp"
#include "parvis/cpu/kernel_args.h"
#include "parvis/host_view.hpp"

namespace parvis::cpu {

constexpr float kinect_depth_q = 0.01f;
constexpr float kinect_colour_q = 0.002199f;

// A sample or colour position packed as (y << 16) | x; -1 = none. Sides are at most 65535.
constexpr std::int32_t no_position = -1;
inline std::int32_t pack_position(int x, int y) {
  return static_cast<std::int32_t>((static_cast<std::uint32_t>(y) << 16) | static_cast<std::uint32_t>(x));
}
inline int position_x(std::int32_t p) { return static_cast<int>(static_cast<std::uint32_t>(p) & 0xffffu); }
inline int position_y(std::int32_t p) { return static_cast<int>(static_cast<std::uint32_t>(p) >> 16); }

// The range of colour rows y_c that one depth row's positions reach (lo > hi: none).
struct RowSpan {
  std::int32_t lo, hi;
};
constexpr RowSpan empty_span{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};

// SPEC 1: the float is range-tested before the conversion, so no out-of-range float is converted
// (NaN fails the test too).
inline bool to_index(float v, int n, int& out) {
  if (!(v > -1.0f && v < static_cast<float>(n))) return false;
  out = static_cast<int>(v);
  return true;
}

// SPEC 0. With finite bounds, passing them implies finite, so NaN and +-inf fail here as well.
inline bool is_measurement(float z, float z_min, float z_max) { return z > 0.0f && z >= z_min && z <= z_max; }

// SPEC 1a step 1 from the normalised (u, v) on: forward Brown-Conrady, products left to right.
inline void distort(const PinholeCamera& c, float u, float v, float& xd, float& yd) {
  float xn, yn;
  distort_normalised(c, u, v, xn, yn);
  xd = (c.fx * xn) + c.cx;
  yd = (c.fy * yn) + c.cy;
}

// SPEC 1a step 1: the raw depth pixel that output pixel (x, y) samples, packed; -1 outside.
inline std::int32_t depth_sample(const PinholeCamera& d, int x, int y) {
  const float u = (static_cast<float>(x) - d.cx) / d.fx;
  const float v = (static_cast<float>(y) - d.cy) / d.fy;
  float xd, yd;
  distort(d, u, v, xd, yd);
  int sx, sy;
  if (!to_index(xd + 0.5f, d.width, sx) || !to_index(yd + 0.5f, d.height, sy)) return no_position;
  return pack_position(sx, sy);
}

// SPEC 1a step 2: the ten terms, products left to right, summed left to right.
inline float kinect_polynomial(const KinectV2Polynomial& p, float a, float b) {
  float w = ((a * a) * a) * p.x3y0;
  w = w + ((b * b) * b) * p.x0y3;
  w = w + ((a * a) * b) * p.x2y1;
  w = w + ((b * b) * a) * p.x1y2;
  w = w + (a * a) * p.x2y0;
  w = w + (b * b) * p.x0y2;
  w = w + (a * b) * p.x1y1;
  w = w + a * p.x1y0;
  w = w + b * p.x0y1;
  w = w + p.x0y0;
  return w;
}

// Tables of the Kinect v2 model for depth rows [y0, y1): the sample, map_x and y_c (-1 where
// y_c lies outside the colour image). Arrays are tight, 512 per row.
inline void kinect_tables_rows(const KinectV2Params& p, std::int32_t* sample, float* map_x, std::int32_t* y_c, int y0,
                               int y1) {
  const PinholeCamera& d = p.depth;
  const KinectV2ColourCamera& c = p.colour;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < d.width; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(d.width) + static_cast<std::size_t>(x);
      sample[i] = depth_sample(d, x, y);
      const float a = (static_cast<float>(x) - d.cx) * kinect_depth_q;
      const float b = (static_cast<float>(y) - d.cy) * kinect_depth_q;
      const float wx = kinect_polynomial(c.mx, a, b);
      const float wy = kinect_polynomial(c.my, a, b);
      map_x[i] = (wx / (c.fx * kinect_colour_q)) - (c.shift_m / c.shift_d);
      int yc;
      y_c[i] = to_index(((wy / kinect_colour_q) + c.cy) + 0.5f, KinectV2Params::colour_height, yc) ? yc : -1;
    }
  }
}

// The generic model's only table: the sample of every output pixel.
inline void generic_tables_rows(const PinholeCamera& d, std::int32_t* sample, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < d.width; ++x)
      sample[static_cast<std::size_t>(y) * static_cast<std::size_t>(d.width) + static_cast<std::size_t>(x)] =
          depth_sample(d, x, y);
}

// Per-frame colour position of the Kinect v2 model (SPEC 1a, "per frame").
struct KinectProjector {
  const float* map_x;
  const std::int32_t* y_c;
  float shift_m, fx, cx_plus_half;  // cx_plus_half = cx_c + 0.5f, as the SPEC groups it
  int colour_width;

  float depth(float raw) const { return raw; }
  std::int32_t operator()(int, int, std::size_t i, float z) const {
    const std::int32_t yc = y_c[i];
    int xc;
    if (yc < 0 || !to_index(((map_x[i] + (shift_m / z)) * fx) + cx_plus_half, colour_width, xc)) return no_position;
    return pack_position(xc, yc);
  }
};

// Per-frame colour position of the generic rig (SPEC 1b).
struct GenericProjector {
  PinholeCamera depth_camera, colour_camera;
  float r[9], t[3];
  float depth_shift;

  float depth(float raw) const { return raw + depth_shift; }
  std::int32_t operator()(int x, int y, std::size_t, float z) const {
    const PinholeCamera& d = depth_camera;
    const float px = ((static_cast<float>(x) - d.cx) * z) / d.fx;
    const float py = ((static_cast<float>(y) - d.cy) * z) / d.fy;
    const float pz = z;
    const float qx = (((r[0] * px) + (r[1] * py)) + (r[2] * pz)) + t[0];
    const float qy = (((r[3] * px) + (r[4] * py)) + (r[5] * pz)) + t[1];
    const float qz = (((r[6] * px) + (r[7] * py)) + (r[8] * pz)) + t[2];
    if (!(qz > 0.0f)) return no_position;  // behind the colour camera (or NaN)
    float u, v;
    distort(colour_camera, qx / qz, qy / qz, u, v);
    int xc, yc;
    if (!to_index(u + 0.5f, colour_camera.width, xc) || !to_index(v + 0.5f, colour_camera.height, yc))
      return no_position;
    return pack_position(xc, yc);
  }
};

// A device table for the fused segmentation; table == nullptr: no class mask is written.
struct SegmentTable {
  const std::uint8_t* table = nullptr;
  LutShifts shifts{};
};

// Host views of a plan's buffers. All at depth size except zbuffer (colour size); position and
// rows are tight arrays (one per depth pixel, one per depth row).
struct RegistrationViews {
  HostView undistorted;  // f32
  HostView index;        // s32
  HostView registered;   // the colour's format
  HostView cloud;        // xyz_f32
  HostView class_mask;   // u8, written only with a SegmentTable
  std::int32_t* position;
  RowSpan* rows;
};

// Copies the colour pixel at a packed position into `to` and returns its class mask.
template <int Channels>
inline std::uint8_t copy_colour(const ConstHostView& colour, std::int32_t p, std::uint8_t* to,
                                const SegmentTable& lut) {
  const std::uint8_t* from = colour.row(position_y(p)) + static_cast<std::size_t>(position_x(p)) * Channels;
  std::memcpy(to, from, Channels);
  if (!lut.table) return 0;
  return lut.table[lut_index(lut.shifts, from[0], from[1], from[2])];
}

// The colour reads follow the positions, a curve through an image too large for the cache that
// the hardware prefetcher does not predict; fetching a few pixels ahead hides most of the latency.
constexpr int colour_prefetch_distance = 16;
template <int Channels>
inline void prefetch_colour(const ConstHostView& colour, const std::int32_t* position, int x, int width) {
#if defined(__GNUC__) || defined(__clang__)
  if (x >= width) return;
  const std::int32_t p = position[x];
  if (p != no_position)
    __builtin_prefetch(colour.row(position_y(p)) + static_cast<std::size_t>(position_x(p)) * Channels);
#else
  (void)colour, (void)position, (void)x, (void)width;
#endif
}

template <int Channels>
inline void clear_colour(std::uint8_t* to) {
  std::memset(to, 0, Channels);
}

// One depth row's outputs, as map_rows and its AVX2 twin write them; classes is null without a LUT.
struct MapRowOutputs {
  float* undistorted;
  std::int32_t* index;
  float* cloud;
  std::uint8_t* registered;
  std::uint8_t* classes;
  std::int32_t* position;
};

inline MapRowOutputs map_row(const RegistrationViews& out, const SegmentTable& lut, int y, std::size_t row_start) {
  return {out.undistorted.row_as<float>(y),
          out.index.row_as<std::int32_t>(y),
          out.cloud.row_as<float>(y),
          out.registered.row(y),
          lut.table ? out.class_mask.row(y) : nullptr,
          out.position + row_start};
}

// The map pass of pixel x of row y (flat index i) from its depth z, `measured` when z is a
// measurement: undistorted depth, point, colour position and flat colour index, and the row's span of
// colour rows. Returns the colour position.
template <typename Projector>
inline std::int32_t map_pixel(const Projector& project, const PinholeCamera& d, bool measured, float z,
                              int colour_width, int x, int y, std::size_t i, const MapRowOutputs& row, RowSpan& span) {
  std::int32_t p = no_position;
  if (measured) {
    row.undistorted[x] = z;
    row.cloud[3 * x + 0] = ((static_cast<float>(x) - d.cx) * z) / d.fx;
    row.cloud[3 * x + 1] = ((static_cast<float>(y) - d.cy) * z) / d.fy;
    row.cloud[3 * x + 2] = z;
    p = project(x, y, i, z);
  } else {
    row.undistorted[x] = 0.0f;
    std::fill_n(row.cloud + 3 * x, 3, std::numeric_limits<float>::quiet_NaN());
  }
  row.position[x] = p;
  if (p != no_position) {
    const int yc = position_y(p);
    row.index[x] = static_cast<std::int32_t>(yc * colour_width + position_x(p));
    span.lo = yc < span.lo ? yc : span.lo;
    span.hi = yc > span.hi ? yc : span.hi;
  } else {
    row.index[x] = -1;
  }
  return p;
}

// The map pass's colour of pixel x: none without a colour position, else (ColourNow) its colour
// and class; without ColourNow zbuffer_band colours the pixels that have a position.
template <int Channels, bool ColourNow>
inline void colour_map_pixel(const ConstHostView& colour, const SegmentTable& lut, std::int32_t p, int x,
                             const MapRowOutputs& row) {
  std::uint8_t* to = row.registered + static_cast<std::size_t>(x) * Channels;
  if (p == no_position) {
    clear_colour<Channels>(to);
    if (row.classes) row.classes[x] = 0;
  } else if constexpr (ColourNow) {
    const std::uint8_t cls = copy_colour<Channels>(colour, p, to, lut);
    if (row.classes) row.classes[x] = cls;
  }
}

// Pass 1 over depth rows [y0, y1). Depth is std::uint16_t or float, Channels 3 or 4. ColourNow
// (no occlusion filter) writes every pixel's registered colour and class mask; otherwise only
// those of pixels without a colour position, the rest being zbuffer_band's.
template <typename Depth, typename Projector, int Channels, bool ColourNow>
void map_rows(const ConstHostView& depth, const std::int32_t* sample, const Projector& project, const PinholeCamera& d,
              float z_min, float z_max, int colour_width, const ConstHostView& colour, const SegmentTable& lut,
              const RegistrationViews& out, int y0, int y1) {
  const int width = depth.width;
  for (int y = y0; y < y1; ++y) {
    const std::size_t row_start = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    const MapRowOutputs row = map_row(out, lut, y, row_start);
    RowSpan span = empty_span;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = row_start + static_cast<std::size_t>(x);
      const std::int32_t s = sample[i];
      float z = 0.0f;
      bool measured = false;
      if (s != no_position) {
        z = project.depth(static_cast<float>(depth.row_as<const Depth>(position_y(s))[position_x(s)]));
        measured = is_measurement(z, z_min, z_max);
      }
      const std::int32_t p = map_pixel(project, d, measured, z, colour_width, x, y, i, row, span);
      colour_map_pixel<Channels, ColourNow>(colour, lut, p, x, row);
    }
    out.rows[y] = span;
  }
}

#if PARVIS_REGISTRATION_AVX2

// The colour positions of eight pixels, as the scalar projectors compute them: `valid` lanes are
// all ones where the pixel has a position (xc, yc); the other lanes of xc and yc are garbage.
struct ColourPositions8 {
  __m256i valid, xc, yc;
};

// KinectProjector, eight pixels at a time.
struct KinectProjector8 {
  const KinectProjector& scalar;
  __m256 shift_m, fx, cx_half, minus_one, width;

  __attribute__((target("avx2"))) explicit KinectProjector8(const KinectProjector& p)
      : scalar(p),
        shift_m(_mm256_set1_ps(p.shift_m)),
        fx(_mm256_set1_ps(p.fx)),
        cx_half(_mm256_set1_ps(p.cx_plus_half)),
        minus_one(_mm256_set1_ps(-1.0f)),
        width(_mm256_set1_ps(static_cast<float>(p.colour_width))) {}

  __attribute__((target("avx2"))) __m256 depth(__m256 raw) const { return raw; }
  // SPEC 1a per frame: x_c, range-tested as a float before the truncating conversion.
  __attribute__((target("avx2"))) ColourPositions8 operator()(std::size_t i, __m256, __m256, __m256 z,
                                                              __m256 measured) const {
    const __m256 map_x = _mm256_loadu_ps(scalar.map_x + i);
    const __m256i yc = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(scalar.y_c + i));
    const __m256 xcf = _mm256_add_ps(_mm256_mul_ps(_mm256_add_ps(map_x, _mm256_div_ps(shift_m, z)), fx), cx_half);
    const __m256 inside =
        _mm256_and_ps(_mm256_cmp_ps(xcf, minus_one, _CMP_GT_OQ), _mm256_cmp_ps(xcf, width, _CMP_LT_OQ));
    const __m256i valid = _mm256_castps_si256(_mm256_and_ps(
        _mm256_and_ps(measured, inside), _mm256_castsi256_ps(_mm256_cmpgt_epi32(yc, _mm256_set1_epi32(-1)))));
    return {valid, _mm256_cvttps_epi32(_mm256_and_ps(_mm256_castsi256_ps(valid), xcf)), yc};
  }
};

// Short names that keep GenericProjector8's formulas readable against the scalar ones.
__attribute__((target("avx2"))) inline __m256 mul(__m256 a, __m256 b) { return _mm256_mul_ps(a, b); }
__attribute__((target("avx2"))) inline __m256 add(__m256 a, __m256 b) { return _mm256_add_ps(a, b); }

// GenericProjector, eight pixels at a time: the point (the cloud's X and Y), the rigid transform,
// the division by depth and the colour camera's distortion (distort_normalised), each product and
// sum in the scalar order.
struct GenericProjector8 {
  const GenericProjector& scalar;
  __m256 shift, r[9], t[3], k1, k2, k3, p1, p2, two_p1, two_p2, one, two, fx, fy, cx, cy, half, minus_one, width,
      height;

  __attribute__((target("avx2"))) explicit GenericProjector8(const GenericProjector& p) : scalar(p) {
    const PinholeCamera& c = p.colour_camera;
    shift = _mm256_set1_ps(p.depth_shift);
    for (int k = 0; k < 9; ++k) r[k] = _mm256_set1_ps(p.r[k]);
    for (int k = 0; k < 3; ++k) t[k] = _mm256_set1_ps(p.t[k]);
    k1 = _mm256_set1_ps(c.k1), k2 = _mm256_set1_ps(c.k2), k3 = _mm256_set1_ps(c.k3);
    p1 = _mm256_set1_ps(c.p1), p2 = _mm256_set1_ps(c.p2);
    two_p1 = _mm256_set1_ps(2.0f * c.p1), two_p2 = _mm256_set1_ps(2.0f * c.p2);
    one = _mm256_set1_ps(1.0f), two = _mm256_set1_ps(2.0f), half = _mm256_set1_ps(0.5f);
    fx = _mm256_set1_ps(c.fx), fy = _mm256_set1_ps(c.fy), cx = _mm256_set1_ps(c.cx), cy = _mm256_set1_ps(c.cy);
    minus_one = _mm256_set1_ps(-1.0f);
    width = _mm256_set1_ps(static_cast<float>(c.width)), height = _mm256_set1_ps(static_cast<float>(c.height));
  }

  __attribute__((target("avx2"))) __m256 depth(__m256 raw) const { return _mm256_add_ps(raw, shift); }
  __attribute__((target("avx2"))) ColourPositions8 operator()(std::size_t, __m256 px, __m256 py, __m256 z,
                                                              __m256 measured) const {
    const __m256 qx = add(add(add(mul(r[0], px), mul(r[1], py)), mul(r[2], z)), t[0]);
    const __m256 qy = add(add(add(mul(r[3], px), mul(r[4], py)), mul(r[5], z)), t[1]);
    const __m256 qz = add(add(add(mul(r[6], px), mul(r[7], py)), mul(r[8], z)), t[2]);
    const __m256 in_front = _mm256_cmp_ps(qz, _mm256_setzero_ps(), _CMP_GT_OQ);
    const __m256 u = _mm256_div_ps(qx, qz), v = _mm256_div_ps(qy, qz);
    const __m256 r2 = add(mul(u, u), mul(v, v));
    const __m256 kr = add(one, mul(add(mul(add(mul(k3, r2), k2), r2), k1), r2));
    const __m256 xd = add(add(mul(u, kr), mul(p2, add(r2, mul(mul(two, u), u)))), mul(mul(two_p1, u), v));
    const __m256 yd = add(add(mul(v, kr), mul(p1, add(r2, mul(mul(two, v), v)))), mul(mul(two_p2, u), v));
    const __m256 xcf = add(add(mul(fx, xd), cx), half), ycf = add(add(mul(fy, yd), cy), half);
    const __m256 inside =
        _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(xcf, minus_one, _CMP_GT_OQ), _mm256_cmp_ps(xcf, width, _CMP_LT_OQ)),
                      _mm256_and_ps(_mm256_cmp_ps(ycf, minus_one, _CMP_GT_OQ), _mm256_cmp_ps(ycf, height, _CMP_LT_OQ)));
    const __m256 valid = _mm256_and_ps(_mm256_and_ps(measured, in_front), inside);
    return {_mm256_castps_si256(valid), _mm256_cvttps_epi32(_mm256_and_ps(valid, xcf)),
            _mm256_cvttps_epi32(_mm256_and_ps(valid, ycf))};
  }
};

// map_rows eight pixels at a time, for either model: the same formulas in the same order, multiply
// then add (no fused multiply-add) and correctly rounded division, so every output bit equals the
// scalar pass's. The raw depth samples are gathered with scalar loads first (a 32-bit gather of
// u16 samples could read past the image), the colour is copied by a scalar loop after.
template <typename Depth, typename Projector, typename Projector8, int Channels, bool ColourNow>
__attribute__((target("avx2"))) void map_rows_avx2(const ConstHostView& depth, const std::int32_t* sample,
                                                   const Projector& project, const PinholeCamera& d, float z_min,
                                                   float z_max, int colour_width, const ConstHostView& colour,
                                                   const SegmentTable& lut, const RegistrationViews& out, int y0,
                                                   int y1) {
  constexpr int chunk = 256;  // pixels per gathered run
  alignas(32) float raw[chunk];
  const Projector8 project8(project);
  const int width = depth.width;
  const __m256 nan = _mm256_set1_ps(std::numeric_limits<float>::quiet_NaN());
  const __m256 zero = _mm256_setzero_ps();
  const __m256 vz_min = _mm256_set1_ps(z_min), vz_max = _mm256_set1_ps(z_max);
  const __m256 cx = _mm256_set1_ps(d.cx), fx = _mm256_set1_ps(d.fx), fy = _mm256_set1_ps(d.fy);
  const __m256i none = _mm256_set1_epi32(-1), vcolour_width = _mm256_set1_epi32(colour_width);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  // Interleaving X, Y, Z of eight pixels into three vectors of xyz triples.
  const __m256i perm_x = _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5);
  const __m256i perm_y = _mm256_setr_epi32(5, 0, 3, 6, 1, 4, 7, 2);
  const __m256i perm_z = _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7);
  for (int y = y0; y < y1; ++y) {
    const std::size_t row_start = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    const MapRowOutputs row = map_row(out, lut, y, row_start);
    const __m256 ym = _mm256_set1_ps(static_cast<float>(y) - d.cy);
    __m256i lo = _mm256_set1_epi32(empty_span.lo), hi = _mm256_set1_epi32(empty_span.hi);
    RowSpan span = empty_span;
    for (int c0 = 0; c0 < width; c0 += chunk) {
      const int c1 = c0 + chunk < width ? c0 + chunk : width;
      for (int x = c0; x < c1; ++x) {
        const std::int32_t s = sample[row_start + static_cast<std::size_t>(x)];
        // No sample: any finite value; the lane is masked out below.
        raw[x - c0] =
            s == no_position ? 0.0f : static_cast<float>(depth.row_as<const Depth>(position_y(s))[position_x(s)]);
      }
      int x = c0;
      for (; x + 8 <= c1; x += 8) {
        const std::size_t i = row_start + static_cast<std::size_t>(x);
        const __m256i s = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sample + i));
        const __m256 z = project8.depth(_mm256_load_ps(raw + (x - c0)));
        const __m256 has_sample = _mm256_castsi256_ps(_mm256_xor_si256(_mm256_cmpeq_epi32(s, none), none));
        const __m256 measured =
            _mm256_and_ps(_mm256_and_ps(has_sample, _mm256_cmp_ps(z, zero, _CMP_GT_OQ)),
                          _mm256_and_ps(_mm256_cmp_ps(z, vz_min, _CMP_GE_OQ), _mm256_cmp_ps(z, vz_max, _CMP_LE_OQ)));
        _mm256_storeu_ps(row.undistorted + x, _mm256_and_ps(measured, z));
        const __m256 xf = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(x), lane));
        const __m256 point_x = _mm256_div_ps(_mm256_mul_ps(_mm256_sub_ps(xf, cx), z), fx);
        const __m256 point_y = _mm256_div_ps(_mm256_mul_ps(ym, z), fy);
        const __m256 px = _mm256_blendv_ps(nan, point_x, measured);
        const __m256 py = _mm256_blendv_ps(nan, point_y, measured);
        const __m256 pz = _mm256_blendv_ps(nan, z, measured);
        const __m256 ax = _mm256_permutevar8x32_ps(px, perm_x);
        const __m256 ay = _mm256_permutevar8x32_ps(py, perm_y);
        const __m256 az = _mm256_permutevar8x32_ps(pz, perm_z);
        float* xyz = row.cloud + 3 * x;
        _mm256_storeu_ps(xyz, _mm256_blend_ps(_mm256_blend_ps(ax, ay, 0x92), az, 0x24));
        _mm256_storeu_ps(xyz + 8, _mm256_blend_ps(_mm256_blend_ps(ax, ay, 0x24), az, 0x49));
        _mm256_storeu_ps(xyz + 16, _mm256_blend_ps(_mm256_blend_ps(ax, ay, 0x49), az, 0x92));
        const ColourPositions8 c = project8(i, point_x, point_y, z, measured);
        const __m256i packed = _mm256_or_si256(_mm256_slli_epi32(c.yc, 16), c.xc);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(row.position + x), _mm256_blendv_epi8(none, packed, c.valid));
        const __m256i flat = _mm256_add_epi32(_mm256_mullo_epi32(c.yc, vcolour_width), c.xc);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(row.index + x), _mm256_blendv_epi8(none, flat, c.valid));
        lo = _mm256_min_epi32(lo, _mm256_blendv_epi8(_mm256_set1_epi32(empty_span.lo), c.yc, c.valid));
        hi = _mm256_max_epi32(hi, _mm256_blendv_epi8(_mm256_set1_epi32(empty_span.hi), c.yc, c.valid));
      }
      for (; x < c1; ++x) {  // the tail of a width that is not a multiple of eight, as map_rows does it
        const std::size_t i = row_start + static_cast<std::size_t>(x);
        const float z = project.depth(raw[x - c0]);
        map_pixel(project, d, sample[i] != no_position && is_measurement(z, z_min, z_max), z, colour_width, x, y, i,
                  row, span);
      }
    }
    alignas(32) std::int32_t l[8], h[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(l), lo);
    _mm256_store_si256(reinterpret_cast<__m256i*>(h), hi);
    for (int k = 0; k < 8; ++k) {
      span.lo = l[k] < span.lo ? l[k] : span.lo;
      span.hi = h[k] > span.hi ? h[k] : span.hi;
    }
    out.rows[y] = span;
    for (int x = 0; x < width; ++x) {
      const std::int32_t p = row.position[x];
      if constexpr (ColourNow) prefetch_colour<Channels>(colour, row.position, x + colour_prefetch_distance, width);
      colour_map_pixel<Channels, ColourNow>(colour, lut, p, x, row);
    }
  }
}
#else
// Named by the dispatch, never used where the build has no AVX2 pass.
struct KinectProjector8;
struct GenericProjector8;
#endif

// Calls visit(y, x, position) for every depth pixel whose colour row y_c lies in [lo, hi]; only
// depth rows whose span reaches that range are scanned.
template <typename Visit>
void for_positions_in_rows(const std::int32_t* position, const RowSpan* rows, int depth_width, int depth_height, int lo,
                           int hi, const Visit& visit) {
  for (int y = 0; y < depth_height; ++y) {
    const RowSpan span = rows[y];
    if (span.hi < lo || span.lo > hi) continue;
    const std::int32_t* p = position + static_cast<std::size_t>(y) * static_cast<std::size_t>(depth_width);
    for (int x = 0; x < depth_width; ++x) {
      if (p[x] == no_position) continue;
      const int yc = position_y(p[x]);
      if (yc < lo || yc > hi) continue;
      visit(y, x, p[x]);
    }
  }
}

// Rows and columns of padding (+inf) around a band's cells in occlusion_band's scratch.
constexpr int occlusion_pad_rows = 1, occlusion_pad_columns = 2;

// The minimum of the 5x3 cells centred on `centre` (rows one stride apart): the z-buffer value
// at that cell, the rest of the window lying in padding or cells that stay +inf.
inline float window_min(const float* centre, std::size_t stride) {
  const float* a = centre - stride - 2;
  const float* b = centre - 2;
  const float* c = centre + stride - 2;
#if defined(__SSE2__)
  __m128 m = _mm_min_ps(_mm_min_ps(_mm_loadu_ps(a), _mm_loadu_ps(b)), _mm_loadu_ps(c));
  m = _mm_min_ps(m, _mm_movehl_ps(m, m));
  m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
  const float four = _mm_cvtss_f32(m);
#else
  float four = a[0];
  for (int k = 0; k < 4; ++k) {
    four = a[k] < four ? a[k] : four;
    four = b[k] < four ? b[k] : four;
    four = c[k] < four ? c[k] : four;
  }
#endif
  float fifth = a[4] < b[4] ? a[4] : b[4];
  fifth = c[4] < fifth ? c[4] : fifth;
  return fifth < four ? fifth : four;
}

// Pass 2 with the filter and without the z-buffer output, over colour rows [r0, r1). The
// occlusion test reads the z-buffer only at each pixel's own cell, and zbuf(x_c, y_c) is the
// minimum z of the positions within +-2 columns and +-1 row of it. So each position scatters its
// z to its own cell only (1 update instead of 15), and each pixel then takes the minimum over the
// 5x3 cells around its own: the same value, exactly (min is exact and order-independent for
// positive floats). `scratch` holds r1 - r0 + 2 rows of colour_width + 4 cells (one padding row
// above and below, two padding columns each side); it is +inf on entry and left +inf on return
// (only the cells written are reset), so it is cleared once per plan, not per band.
template <int Channels>
void occlusion_band(const std::int32_t* position, const RowSpan* rows, const HostView& scratch,
                    const ConstHostView& colour, const SegmentTable& lut, const RegistrationViews& out, int r0,
                    int r1) {
  // Everything the loops use is a local: the loops store bytes, which may alias any member the
  // compiler would otherwise reload after every store.
  const float inf = std::numeric_limits<float>::infinity();
  const int dw = out.undistorted.width, dh = out.undistorted.height;
  const std::size_t stride = scratch.stride / sizeof(float);
  const int top = r0 - occlusion_pad_rows;  // colour row of the scratch's first row
  float* const cells = scratch.row_as<float>(0) + occlusion_pad_columns;
  const auto cell = [cells, stride, top](std::int32_t p) {
    return cells + static_cast<std::size_t>(position_y(p) - top) * stride + static_cast<std::size_t>(position_x(p));
  };
  const std::uint8_t* const depth_base = out.undistorted.data;
  const std::size_t depth_stride = out.undistorted.stride;
  const auto z_row = [depth_base, depth_stride](int y) {
    return reinterpret_cast<const float*>(depth_base + static_cast<std::size_t>(y) * depth_stride);
  };
  // Positions in rows r0-1 .. r1 have windows reaching the band; the band's own are r0 .. r1-1.
  const unsigned reach = static_cast<unsigned>(r1 - top), own = static_cast<unsigned>(r1 - r0);
  const auto reaches = [top, reach](std::int32_t p) {
    return p != no_position && static_cast<unsigned>(position_y(p) - top) <= reach;
  };
  const auto owned = [r0, own](std::int32_t p) {
    return p != no_position && static_cast<unsigned>(position_y(p) - r0) < own;
  };
  for (int y = 0; y < dh; ++y) {
    if (rows[y].hi < top || rows[y].lo > r1) continue;
    const std::int32_t* p = position + static_cast<std::size_t>(y) * static_cast<std::size_t>(dw);
    const float* z = z_row(y);
    for (int x = 0; x < dw; ++x) {
      if (!reaches(p[x])) continue;
      float& c = *cell(p[x]);
      c = z[x] < c ? z[x] : c;
    }
  }
  const std::uint8_t* const colour_base = colour.data;
  const std::size_t colour_stride = colour.stride;
  const std::uint8_t* const table = lut.table;
  const LutShifts shifts = lut.shifts;
  for (int y = 0; y < dh; ++y) {
    if (rows[y].hi < r0 || rows[y].lo > r1 - 1) continue;
    const std::int32_t* p = position + static_cast<std::size_t>(y) * static_cast<std::size_t>(dw);
    const float* z = z_row(y);
    std::uint8_t* registered = out.registered.row(y);
    std::uint8_t* classes = table ? out.class_mask.row(y) : nullptr;
    for (int x = 0; x < dw; ++x) {
#if defined(__GNUC__) || defined(__clang__)
      if (x + colour_prefetch_distance < dw) {
        const std::int32_t ahead = p[x + colour_prefetch_distance];
        if (owned(ahead))
          __builtin_prefetch(colour_base + static_cast<std::size_t>(position_y(ahead)) * colour_stride +
                             static_cast<std::size_t>(position_x(ahead)) * Channels);
      }
#endif
      const std::int32_t q = p[x];
      if (!owned(q)) continue;
      const float nearest = window_min(cell(q), stride);
      std::uint8_t* to = registered + static_cast<std::size_t>(x) * Channels;
      std::uint8_t cls = 0;
      if ((z[x] - nearest) / z[x] <= 0.01f) {
        const std::uint8_t* from = colour_base + static_cast<std::size_t>(position_y(q)) * colour_stride +
                                   static_cast<std::size_t>(position_x(q)) * Channels;
        std::memcpy(to, from, Channels);
        if (table) cls = table[lut_index(shifts, from[0], from[1], from[2])];
      } else {
        std::memset(to, 0, Channels);
      }
      if (classes) classes[x] = cls;
    }
  }
  for (int y = 0; y < dh; ++y) {
    if (rows[y].hi < top || rows[y].lo > r1) continue;
    const std::int32_t* p = position + static_cast<std::size_t>(y) * static_cast<std::size_t>(dw);
    for (int x = 0; x < dw; ++x)
      if (reaches(p[x])) *cell(p[x]) = inf;
  }
}

// Pass 2 over colour rows [r0, r1): the band's z-buffer rows live in `scratch` (row v - r0 holds
// colour row v; at least r1 - r0 rows of the colour width), a small per-thread buffer that stays
// in cache, so a frame never streams a colour-sized z-buffer through memory. With `resolve` (the
// filter) the band then decides the pixels whose own cell lies in it; with `zbuffer` non-empty
// the band's rows are copied there (the optional z-buffer output).
template <int Channels>
void zbuffer_band(const std::int32_t* position, const RowSpan* rows, const HostView& scratch, bool resolve,
                  const HostView& zbuffer, const ConstHostView& colour, const SegmentTable& lut,
                  const RegistrationViews& out, int r0, int r1) {
  const float inf = std::numeric_limits<float>::infinity();
  const int dw = out.undistorted.width, dh = out.undistorted.height, cw = scratch.width;
  for (int v = r0; v < r1; ++v) {
    float* row = scratch.row_as<float>(v - r0);
    for (int u = 0; u < cw; ++u) row[u] = inf;
  }
  // Windows reach rows y_c-1 .. y_c+1, so positions in rows r0-1 .. r1 touch the band.
  for_positions_in_rows(position, rows, dw, dh, r0 - 1, r1, [&](int y, int x, std::int32_t p) {
    const float z = out.undistorted.row_as<const float>(y)[x];
    const int xc = position_x(p), yc = position_y(p);
    const int u0 = xc - 2 < 0 ? 0 : xc - 2;
    const int u1 = xc + 3 > cw ? cw : xc + 3;
    const int v0 = yc - 1 < r0 ? r0 : yc - 1;
    const int v1 = yc + 2 > r1 ? r1 : yc + 2;
    for (int v = v0; v < v1; ++v) {
      float* row = scratch.row_as<float>(v - r0) + u0;
      if (u1 - u0 == 5) {
        // The common, interior case: a fixed width the compiler unrolls.
        for (int k = 0; k < 5; ++k) row[k] = z < row[k] ? z : row[k];
      } else {
        for (int k = 0; k < u1 - u0; ++k) row[k] = z < row[k] ? z : row[k];
      }
    }
  });
  if (zbuffer.data)
    for (int v = r0; v < r1; ++v)
      std::memcpy(zbuffer.row(v), scratch.row(v - r0), static_cast<std::size_t>(cw) * sizeof(float));
  if (!resolve) return;
  // The band's rows are final now: resolve the pixels whose own cell lies in them.
  for_positions_in_rows(position, rows, dw, dh, r0, r1 - 1, [&](int y, int x, std::int32_t p) {
    const float z = out.undistorted.row_as<const float>(y)[x];
    const float nearest = scratch.row_as<const float>(position_y(p) - r0)[position_x(p)];
    std::uint8_t* to = out.registered.row(y) + static_cast<std::size_t>(x) * Channels;
    std::uint8_t cls = 0;
    if ((z - nearest) / z <= 0.01f)
      cls = copy_colour<Channels>(colour, p, to, lut);
    else
      clear_colour<Channels>(to);
    if (lut.table) out.class_mask.row(y)[x] = cls;
  });
}

}  // namespace parvis::cpu
