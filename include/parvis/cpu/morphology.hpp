#pragma once
// CPU body of 3-of-8 morphology: rows [y0, y1) of `out` from the whole of `in`. Usable on its own on
// host memory; `in` and `out` must not overlap.
//
// Interior pixels go through a branch-free, vectorisable loop (see morph_rows); the first and last
// rows and columns, where out-of-image neighbours must be skipped, through a bounds-tested scalar path.

#include <cstdint>

#include "parvis/host_view.hpp"

namespace parvis::cpu {

// Is `value` a neighbour that votes for flipping a pixel under this operation?
template <bool Erode>
inline std::uint8_t votes(std::uint8_t value) {
  return Erode ? static_cast<std::uint8_t>(value == 0) : static_cast<std::uint8_t>(value != 0);
}

inline std::uint8_t one_if_set(std::uint8_t value) {
  return value < 1 ? value : 1;
}

template <bool Erode>
inline std::uint8_t morph_result(std::uint8_t self, unsigned count, unsigned threshold) {
  const bool foreground = self != 0;
  const bool flip = count >= threshold;
  return (Erode ? (foreground && !flip) : (foreground || flip)) ? 255 : 0;
}

// Bounds-tested pixel, for the image border.
template <bool Erode>
inline std::uint8_t morph_pixel_checked(const ConstHostView& in, int x, int y, unsigned threshold) {
  unsigned count = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    const int ny = y + dy;
    if (ny < 0 || ny >= in.height) continue;
    const std::uint8_t* row = in.row(ny);
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = x + dx;
      if ((dx == 0 && dy == 0) || nx < 0 || nx >= in.width) continue;
      count += votes<Erode>(row[nx]);
    }
  }
  return morph_result<Erode>(in.row(y)[x], count, threshold);
}

template <bool Erode>
void morph_rows(const ConstHostView& in, const HostView& out, unsigned threshold, int y0, int y1) {
  const int w = in.width;
  const int h = in.height;
  for (int y = y0; y < y1; ++y) {
    std::uint8_t* o = out.row(y);
    if (y == 0 || y == h - 1 || w < 3) {
      for (int x = 0; x < w; ++x) o[x] = morph_pixel_checked<Erode>(in, x, y, threshold);
      continue;
    }
    const std::uint8_t* __restrict up = in.row(y - 1);
    const std::uint8_t* __restrict mid = in.row(y);
    const std::uint8_t* __restrict down = in.row(y + 1);
    std::uint8_t* __restrict dst = o;
    o[0] = morph_pixel_checked<Erode>(in, 0, y, threshold);
    // Interior pixels have all 8 neighbours, so erosion's "at least t background neighbours" is "at
    // most 8 - t foreground ones" and both operations need only the foreground count. It is built
    // from 3-pixel column sums over a tile (each column is shared by three pixels), in 8-bit lanes
    // (a count never exceeds 9) without branches, so the compiler vectorises both loops.
    const std::uint8_t erode_keep_above = static_cast<std::uint8_t>(8 - threshold);
    const std::uint8_t dilate_at_least = static_cast<std::uint8_t>(threshold);
    constexpr int tile = 256;
    std::uint8_t column[tile + 2];
    for (int x0 = 1; x0 < w - 1; x0 += tile) {
      const int n = w - 1 - x0 < tile ? w - 1 - x0 : tile;
      for (int i = 0; i < n + 2; ++i)
        column[i] = static_cast<std::uint8_t>(one_if_set(up[x0 - 1 + i]) + one_if_set(mid[x0 - 1 + i]) +
                                              one_if_set(down[x0 - 1 + i]));
      for (int i = 0; i < n; ++i) {
        const std::uint8_t self = one_if_set(mid[x0 + i]);
        const std::uint8_t neighbours = static_cast<std::uint8_t>(column[i] + column[i + 1] + column[i + 2] - self);
        const std::uint8_t result = Erode ? static_cast<std::uint8_t>(self & (neighbours > erode_keep_above ? 1 : 0))
                                          : static_cast<std::uint8_t>(self | (neighbours >= dilate_at_least ? 1 : 0));
        dst[x0 + i] = static_cast<std::uint8_t>(result * 255);
      }
    }
    o[w - 1] = morph_pixel_checked<Erode>(in, w - 1, y, threshold);
  }
}

}  // namespace parvis::cpu
