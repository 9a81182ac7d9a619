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
//
// SPEC 6 asks for floor((x_max - x) / cell) tested against [0, rows). For rows an integer,
// floor(q) >= 0 exactly when q >= 0 and floor(q) < rows exactly when q < rows, and on [0, rows)
// floor is truncation, so the test runs on q and the conversion truncates: the same bins without
// a call to floor (which is a library call on baseline x86-64). NaN fails every comparison.
inline int height_bin(const HeightBinning& b, float X, float Y, float Z) {
  const float x = ((b.r[0] * X + b.r[1] * Y) + b.r[2] * Z) + b.t[0];
  const float y = ((b.r[3] * X + b.r[4] * Y) + b.r[5] * Z) + b.t[1];
  const float z = ((b.r[6] * X + b.r[7] * Y) + b.r[8] * Z) + b.t[2];
  const float row = (b.x_max - x) / b.cell;
  const float col = (b.y_max - y) / b.cell;
  // A non-finite input makes x or y non-finite (inf, or NaN from 0 * inf), which fails here too;
  // the explicit test keeps that obvious. Tested on the float so nothing out of range is converted.
  const bool finite = std::isfinite(X) && std::isfinite(Y) && std::isfinite(Z);
  const bool inside =
      row >= 0.0f && row < static_cast<float>(b.rows) && col >= 0.0f && col < static_cast<float>(b.cols);
  // With increasing edges, the number of edges at or below z is the band index + 1.
  int above = 0;
  for (int k = 0; k <= b.bands; ++k) above += z >= b.edges[k] ? 1 : 0;
  if (!(finite && inside) || above == 0 || above > b.bands) return -1;
  return ((above - 1) * b.rows + static_cast<int>(row)) * b.cols + static_cast<int>(col);
}

// Counts a block of at most `block_points` consecutive points (interleaved xyz). The same floats as
// height_bin(), arranged as loops over the block so that the compiler vectorises the transform and,
// above all, the two divisions (a scalar float division is the costliest step per point; a vector
// division rounds every lane exactly like it). The explicit finiteness test is left out here: a
// non-finite coordinate always makes x or y non-finite (inf, or NaN from 0 * inf), which fails the
// range test, so the bins are the same.
constexpr int block_points = 64;

inline void height_hist_block(const float* __restrict xyz, int n, const HeightBinning& b, std::uint32_t* bins) {
  float cx[block_points], cy[block_points], cz[block_points];
  float row[block_points], col[block_points], z[block_points];
  int above[block_points];
  // Deinterleaved first, so the arithmetic below runs on full vectors.
  for (int i = 0; i < n; ++i) {
    cx[i] = xyz[3 * i];
    cy[i] = xyz[3 * i + 1];
    cz[i] = xyz[3 * i + 2];
  }
  for (int i = 0; i < n; ++i) {
    const float X = cx[i], Y = cy[i], Z = cz[i];
    const float x = ((b.r[0] * X + b.r[1] * Y) + b.r[2] * Z) + b.t[0];
    const float y = ((b.r[3] * X + b.r[4] * Y) + b.r[5] * Z) + b.t[1];
    z[i] = ((b.r[6] * X + b.r[7] * Y) + b.r[8] * Z) + b.t[2];
    row[i] = (b.x_max - x) / b.cell;
    col[i] = (b.y_max - y) / b.cell;
    above[i] = 0;
  }
  for (int k = 0; k <= b.bands; ++k) {
    const float edge = b.edges[k];
    for (int i = 0; i < n; ++i) above[i] += z[i] >= edge ? 1 : 0;
  }
  const float rows = static_cast<float>(b.rows), cols = static_cast<float>(b.cols);
  for (int i = 0; i < n; ++i) {
    if (!(row[i] >= 0.0f && row[i] < rows && col[i] >= 0.0f && col[i] < cols) || above[i] == 0 || above[i] > b.bands)
      continue;
    ++bins[((above[i] - 1) * b.rows + static_cast<int>(row[i])) * b.cols + static_cast<int>(col[i])];
  }
}

inline void height_hist_rows(const ConstHostView& cloud, const HeightBinning& b, std::uint32_t* bins, int y0, int y1) {
  for (int y = y0; y < y1; ++y) {
    const float* p = cloud.row_as<const float>(y);
    for (int x0 = 0; x0 < cloud.width; x0 += block_points) {
      const int n = cloud.width - x0 < block_points ? cloud.width - x0 : block_points;
      height_hist_block(p + 3 * x0, n, b, bins);
    }
  }
}

}  // namespace parvis::cpu
