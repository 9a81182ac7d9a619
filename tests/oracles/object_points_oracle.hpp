// Scalar oracle for SPEC section 7 (object point determination).
// Choice (the library's documented one): the centre of cell (row r, column c) is
//   x = x_max - (r + 0.5f) * cell,   y = y_max - (c + 0.5f) * cell.
// All arithmetic is float, one operation per statement, in the SPEC's order:
//   d = max(sqrt(dx*dx + dy*dy), 300.f);  present = count > 0 &&
//   (count * (d/1000.f)) * (d/1000.f) >= threshold.
// Without distance compensation: present = count > 0 && (float)count >= threshold.
// The object map is 0/1: 1 where bit `code` of object_class_bitmask is set.
#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "height_hist_oracle.hpp"  // GridRef

namespace parvis_oracle {

inline bool op_band_present(uint32_t count, float d, float threshold, bool compensate) {
  if (count == 0) return false;
  const float n = static_cast<float>(count);
  if (!compensate) return n >= threshold;
  const float q = d / 1000.f;
  const float nq = n * q;
  const float nqq = nq * q;
  return nqq >= threshold;
}

// Codes from the SPEC's table.
inline uint8_t op_class_code(bool low, bool mid, bool high) {
  if (high) return (low || mid) ? 3 : 4;
  if (mid) return 2;  // low + mid, or mid only
  if (low) return 1;  // low only
  return 0;
}

inline void object_points(const std::vector<std::vector<uint32_t>>& bands, const GridRef& g, float cam_x, float cam_y,
                          const float thresholds[3], bool distance_compensation, uint8_t object_class_bitmask,
                          std::vector<uint8_t>& class_map, std::vector<uint8_t>& object_map) {
  const size_t plane = static_cast<size_t>(g.rows) * static_cast<size_t>(g.cols);
  if (bands.size() != 3) throw std::invalid_argument("object_points: need exactly 3 band planes");
  for (const auto& b : bands)
    if (b.size() != plane) throw std::invalid_argument("object_points: band plane size");

  class_map.assign(plane, 0);
  object_map.assign(plane, 0);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const float rh = static_cast<float>(r) + 0.5f;
      const float roff = rh * g.cell;
      const float x = g.x_max - roff;
      const float ch = static_cast<float>(c) + 0.5f;
      const float coff = ch * g.cell;
      const float y = g.y_max - coff;

      const float dx = x - cam_x;
      const float dy = y - cam_y;
      const float dxx = dx * dx;
      const float dyy = dy * dy;
      const float s = dxx + dyy;
      const float dist = std::sqrt(s);
      const float d = dist > 300.f ? dist : 300.f;

      const size_t i = static_cast<size_t>(r) * static_cast<size_t>(g.cols) + c;
      const bool low = op_band_present(bands[0][i], d, thresholds[0], distance_compensation);
      const bool mid = op_band_present(bands[1][i], d, thresholds[1], distance_compensation);
      const bool high = op_band_present(bands[2][i], d, thresholds[2], distance_compensation);

      const uint8_t code = op_class_code(low, mid, high);
      class_map[i] = code;
      object_map[i] = ((object_class_bitmask >> code) & 1u) ? 1 : 0;
    }
  }
}

}  // namespace parvis_oracle
