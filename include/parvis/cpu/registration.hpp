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

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "parvis/camera_model.hpp"
#include "parvis/cpu/lut_segment.hpp"
#include "parvis/host_view.hpp"

namespace parvis::cpu {

constexpr float kinect_depth_q = 0.01f;
constexpr float kinect_colour_q = 0.002199f;

// A sample or colour position packed as (y << 16) | x; -1 = none. Sides are at most 65535.
constexpr std::int32_t no_position = -1;
inline std::int32_t pack_position(int x, int y) {
  return static_cast<std::int32_t>((static_cast<std::uint32_t>(y) << 16) | static_cast<std::uint32_t>(x));
}
inline int position_x(std::int32_t p) {
  return static_cast<int>(static_cast<std::uint32_t>(p) & 0xffffu);
}
inline int position_y(std::int32_t p) {
  return static_cast<int>(static_cast<std::uint32_t>(p) >> 16);
}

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
inline bool is_measurement(float z, float z_min, float z_max) {
  return z > 0.0f && z >= z_min && z <= z_max;
}

// SPEC 1a step 1 from the normalised (u, v) on: forward Brown-Conrady, products left to right.
inline void distort(const PinholeCamera& c, float u, float v, float& xd, float& yd) {
  const float r2 = (u * u) + (v * v);
  const float kr = 1.0f + ((((c.k3 * r2) + c.k2) * r2) + c.k1) * r2;
  xd = (c.fx * (((u * kr) + (c.p2 * (r2 + ((2.0f * u) * u)))) + (((2.0f * c.p1) * u) * v))) + c.cx;
  yd = (c.fy * (((v * kr) + (c.p1 * (r2 + ((2.0f * v) * v)))) + (((2.0f * c.p2) * u) * v))) + c.cy;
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
  const LutShifts& s = lut.shifts;
  return lut.table[(static_cast<std::uint32_t>(from[0] >> s.shift0) << s.bits12) |
                   (static_cast<std::uint32_t>(from[1] >> s.shift1) << s.bits2) |
                   static_cast<std::uint32_t>(from[2] >> s.shift2)];
}

template <int Channels>
inline void clear_colour(std::uint8_t* to) {
  std::memset(to, 0, Channels);
}

// Pass 1 over depth rows [y0, y1). Depth is std::uint16_t or float, Channels 3 or 4. ColourNow
// (no occlusion filter) writes every pixel's registered colour and class mask; otherwise only
// those of pixels without a colour position, the rest being zbuffer_band's.
template <typename Depth, typename Projector, int Channels, bool ColourNow>
void map_rows(const ConstHostView& depth, const std::int32_t* sample, const Projector& project, const PinholeCamera& d,
              float z_min, float z_max, int colour_width, const ConstHostView& colour, const SegmentTable& lut,
              const RegistrationViews& out, int y0, int y1) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int width = depth.width;
  for (int y = y0; y < y1; ++y) {
    float* undistorted = out.undistorted.row_as<float>(y);
    std::int32_t* index = out.index.row_as<std::int32_t>(y);
    float* cloud = out.cloud.row_as<float>(y);
    std::uint8_t* registered = out.registered.row(y);
    std::uint8_t* classes = lut.table ? out.class_mask.row(y) : nullptr;
    const std::size_t row_start = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    std::int32_t* position = out.position + row_start;
    RowSpan span = empty_span;
    const float ym = static_cast<float>(y) - d.cy;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = row_start + static_cast<std::size_t>(x);
      const std::int32_t s = sample[i];
      float z = 0.0f;
      bool measured = false;
      if (s != no_position) {
        z = project.depth(static_cast<float>(depth.row_as<const Depth>(position_y(s))[position_x(s)]));
        measured = is_measurement(z, z_min, z_max);
      }
      std::int32_t p = no_position;
      if (measured) {
        undistorted[x] = z;
        cloud[3 * x + 0] = ((static_cast<float>(x) - d.cx) * z) / d.fx;
        cloud[3 * x + 1] = (ym * z) / d.fy;
        cloud[3 * x + 2] = z;
        p = project(x, y, i, z);
      } else {
        undistorted[x] = 0.0f;
        cloud[3 * x + 0] = nan;
        cloud[3 * x + 1] = nan;
        cloud[3 * x + 2] = nan;
      }
      position[x] = p;
      if (p != no_position) {
        const int yc = position_y(p);
        index[x] = static_cast<std::int32_t>(yc * colour_width + position_x(p));
        span.lo = yc < span.lo ? yc : span.lo;
        span.hi = yc > span.hi ? yc : span.hi;
      } else {
        index[x] = -1;
      }
      std::uint8_t* to = registered + static_cast<std::size_t>(x) * Channels;
      if (p == no_position) {
        clear_colour<Channels>(to);
        if (classes) classes[x] = 0;
      } else if constexpr (ColourNow) {
        const std::uint8_t cls = copy_colour<Channels>(colour, p, to, lut);
        if (classes) classes[x] = cls;
      }
    }
    out.rows[y] = span;
  }
}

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
