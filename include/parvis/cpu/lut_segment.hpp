#pragma once
// CPU body of LUT segmentation: rows [y0, y1) of a view. Usable on its own on host memory.

#include <cstdint>

#include "parvis/host_view.hpp"

namespace parvis::cpu {

struct LutShifts {
  unsigned shift0, shift1, shift2;  // 8 - bits of each channel
  unsigned bits12, bits2;           // bits of c1 + c2, bits of c2
};

// class_bit == 0 writes the class mask; otherwise 255 where (mask & class_bit) != 0, else 0.
template <int Channels>
void lut_segment_rows(const ConstHostView& colour, const std::uint8_t* table, const LutShifts& s,
                      std::uint8_t class_bit, const HostView& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* p = colour.row(y);
    std::uint8_t* o = out.row(y);
    const int width = colour.width;
    if (class_bit == 0) {
      for (int x = 0; x < width; ++x, p += Channels) {
        const std::uint32_t index = (static_cast<std::uint32_t>(p[0] >> s.shift0) << s.bits12) |
                                    (static_cast<std::uint32_t>(p[1] >> s.shift1) << s.bits2) |
                                    static_cast<std::uint32_t>(p[2] >> s.shift2);
        o[x] = table[index];
      }
    } else {
      for (int x = 0; x < width; ++x, p += Channels) {
        const std::uint32_t index = (static_cast<std::uint32_t>(p[0] >> s.shift0) << s.bits12) |
                                    (static_cast<std::uint32_t>(p[1] >> s.shift1) << s.bits2) |
                                    static_cast<std::uint32_t>(p[2] >> s.shift2);
        o[x] = (table[index] & class_bit) ? 255 : 0;
      }
    }
  }
}

}  // namespace parvis::cpu
