// Scalar oracle for SPEC section 3 (3-of-8 morphology).
// Reads `mask`, writes a separate output (never in place). Out-of-image
// neighbours never count, so border pixels simply have fewer neighbours.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace parvis_oracle {

inline std::vector<uint8_t> morph_3of8(const std::vector<uint8_t>& mask, int width, int height, bool erode,
                                       int threshold) {
  if (width < 0 || height < 0 || mask.size() != static_cast<size_t>(width) * static_cast<size_t>(height))
    throw std::invalid_argument("morph_3of8: mask size does not match width*height");
  if (threshold < 1 || threshold > 8) throw std::invalid_argument("morph_3of8: threshold must be in 1..8");

  auto fg = [&](int x, int y) { return mask[static_cast<size_t>(y) * width + x] != 0; };
  std::vector<uint8_t> out(mask.size(), 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool self = fg(x, y);
      int opposite = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          if (fg(nx, ny) != self) ++opposite;
        }
      }
      bool result = self;
      // Erosion only ever flips foreground, dilation only background.
      if (erode && self && opposite >= threshold) result = false;
      if (!erode && !self && opposite >= threshold) result = true;
      out[static_cast<size_t>(y) * width + x] = result ? 255 : 0;
    }
  }
  return out;
}

}  // namespace parvis_oracle
