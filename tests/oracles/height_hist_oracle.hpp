// Scalar oracle for SPEC section 6 (ground-plane height histograms).
// Every float expression is split into single-operation statements on float
// variables so that, with -ffp-contract=off, it rounds exactly in the SPEC's
// written order: p_i = ((r_i0*X + r_i1*Y) + r_i2*Z) + t_i. No double anywhere.
// Points with any non-finite camera coordinate are ignored. The row/column
// range test is done on the float before converting, so no out-of-range float
// is ever converted to int.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace parvis_oracle {

struct GridRef {
  float cell = 50, x_max = 8000, y_max = 4000;
  int rows = 160, cols = 160;
  std::vector<float> band_edges{30, 250, 800, 2500};
};

// One row of R applied to (X, Y, Z) plus t_i, rounded step by step.
inline float hh_transform_row(const float* r, float X, float Y, float Z, float t) {
  const float a = r[0] * X;
  const float b = r[1] * Y;
  const float ab = a + b;
  const float c = r[2] * Z;
  const float abc = ab + c;
  return abc + t;
}

inline std::vector<std::vector<uint32_t>> height_hist(const float* cloud_xyz, size_t n_points, const float R[9],
                                                      const float t[3], const GridRef& g) {
  if (g.rows <= 0 || g.cols <= 0 || g.band_edges.size() < 2 || !(g.cell > 0.0f))
    throw std::invalid_argument("height_hist: bad grid");
  if (n_points > 0 && cloud_xyz == nullptr) throw std::invalid_argument("height_hist: null cloud");

  const size_t n_bands = g.band_edges.size() - 1;
  const size_t plane = static_cast<size_t>(g.rows) * static_cast<size_t>(g.cols);
  std::vector<std::vector<uint32_t>> bands(n_bands, std::vector<uint32_t>(plane, 0));

  for (size_t i = 0; i < n_points; ++i) {
    const float X = cloud_xyz[3 * i + 0];
    const float Y = cloud_xyz[3 * i + 1];
    const float Z = cloud_xyz[3 * i + 2];
    if (!std::isfinite(X) || !std::isfinite(Y) || !std::isfinite(Z)) continue;

    const float x = hh_transform_row(R + 0, X, Y, Z, t[0]);
    const float y = hh_transform_row(R + 3, X, Y, Z, t[1]);
    const float z = hh_transform_row(R + 6, X, Y, Z, t[2]);

    const float fx = g.x_max - x;
    const float qx = fx / g.cell;
    const float rf = std::floor(qx);
    const float fy = g.y_max - y;
    const float qy = fy / g.cell;
    const float cf = std::floor(qy);
    // NaN (e.g. inf - inf after the transform) fails these tests and is dropped.
    if (!(rf >= 0.0f && rf < static_cast<float>(g.rows))) continue;
    if (!(cf >= 0.0f && cf < static_cast<float>(g.cols))) continue;
    const size_t r = static_cast<size_t>(rf);
    const size_t c = static_cast<size_t>(cf);

    for (size_t k = 0; k < n_bands; ++k) {
      if (g.band_edges[k] <= z && z < g.band_edges[k + 1]) {
        bands[k][r * static_cast<size_t>(g.cols) + c] += 1;
        break;  // bands are half-open and disjoint when edges increase
      }
    }
  }
  return bands;
}

}  // namespace parvis_oracle
