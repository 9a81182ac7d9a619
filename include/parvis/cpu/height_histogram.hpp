#pragma once
// CPU body of ground-plane height histograms: counts the points of cloud rows [y0, y1) into `bins`
// (bands planes of rows * cols counts, plane after plane). Usable on its own on host memory.
//
// Every float operation is written in the SPEC's order, one rounding per operation (the library
// compiles with -ffp-contract=off), so the bin of every point equals the OpenCL kernel's.

#include <cmath>
#include <cstdint>

#include "parvis/host_view.hpp"

namespace parvis::cpu {

struct HeightBinning {
  float r[9];  // robot <- camera rotation, row-major
  float t[3];
  float cell, x_max, y_max;
  int rows, cols, bands;
  float edges[9];  // bands + 1 used
};

// The bin index band * rows * cols + row * cols + col of a camera-frame point, or -1.
inline int height_bin(const HeightBinning& b, float X, float Y, float Z) {
  if (!(std::isfinite(X) && std::isfinite(Y) && std::isfinite(Z))) return -1;
  const float x = ((b.r[0] * X + b.r[1] * Y) + b.r[2] * Z) + b.t[0];
  const float y = ((b.r[3] * X + b.r[4] * Y) + b.r[5] * Z) + b.t[1];
  const float z = ((b.r[6] * X + b.r[7] * Y) + b.r[8] * Z) + b.t[2];
  const float row = std::floor((b.x_max - x) / b.cell);
  const float col = std::floor((b.y_max - y) / b.cell);
  // Tested on the float so that no out-of-range value is ever converted; NaN fails both tests.
  if (!(row >= 0.0f && row < static_cast<float>(b.rows) && col >= 0.0f && col < static_cast<float>(b.cols))) return -1;
  // With increasing edges, the number of edges at or below z is the band index + 1.
  int above = 0;
  for (int k = 0; k <= b.bands; ++k) above += z >= b.edges[k] ? 1 : 0;
  if (above == 0 || above > b.bands) return -1;
  return ((above - 1) * b.rows + static_cast<int>(row)) * b.cols + static_cast<int>(col);
}

inline void height_hist_rows(const ConstHostView& cloud, const HeightBinning& b, std::uint32_t* bins, int y0, int y1) {
  for (int y = y0; y < y1; ++y) {
    const float* p = cloud.row_as<const float>(y);
    for (int x = 0; x < cloud.width; ++x, p += 3) {
      const int bin = height_bin(b, p[0], p[1], p[2]);
      if (bin >= 0) ++bins[bin];
    }
  }
}

}  // namespace parvis::cpu
