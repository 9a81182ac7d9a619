// Scalar oracle for SPEC section 4 (connected component labelling).
// Canonical label = 1 + column-major index x*height + y of the component's first
// pixel in column-major order. Seeds are visited in that same order, so the first
// unlabelled foreground pixel met is by construction its component's first pixel.
// Flood fill uses an explicit stack so large components cannot overflow the call stack.
#pragma once
#include <algorithm>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace parvis_oracle {

inline std::vector<int32_t> ccl_canonical(const std::vector<uint8_t>& mask, int width, int height,
                                          int connectivity /*4 or 8*/) {
  if (width < 0 || height < 0 || mask.size() != static_cast<size_t>(width) * static_cast<size_t>(height))
    throw std::invalid_argument("ccl_canonical: mask size does not match width*height");
  if (connectivity != 4 && connectivity != 8) throw std::invalid_argument("ccl_canonical: connectivity must be 4 or 8");
  if (static_cast<int64_t>(width) * height >= INT64_C(2147483647))
    throw std::invalid_argument("ccl_canonical: width*height must be < 2^31-1");

  auto idx = [&](int x, int y) { return static_cast<size_t>(y) * width + x; };
  std::vector<int32_t> labels(mask.size(), 0);
  std::vector<std::pair<int, int>> stack;

  for (int x = 0; x < width; ++x) {
    for (int y = 0; y < height; ++y) {
      if (mask[idx(x, y)] == 0 || labels[idx(x, y)] != 0) continue;
      const int32_t label = 1 + x * height + y;
      labels[idx(x, y)] = label;
      stack.push_back({x, y});
      while (!stack.empty()) {
        const auto [px, py] = stack.back();
        stack.pop_back();
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            if (connectivity == 4 && dx != 0 && dy != 0) continue;
            const int nx = px + dx, ny = py + dy;
            if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
            if (mask[idx(nx, ny)] == 0 || labels[idx(nx, ny)] != 0) continue;
            labels[idx(nx, ny)] = label;
            stack.push_back({nx, ny});
          }
        }
      }
    }
  }
  return labels;
}

// Maps canonical labels to 1..N numbered in increasing canonical order; 0 stays 0.
inline std::vector<int32_t> compact_labels(const std::vector<int32_t>& canonical) {
  std::vector<int32_t> distinct;
  for (int32_t l : canonical)
    if (l != 0) distinct.push_back(l);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());

  std::map<int32_t, int32_t> to_compact;
  for (size_t i = 0; i < distinct.size(); ++i) to_compact[distinct[i]] = static_cast<int32_t>(i + 1);

  std::vector<int32_t> out(canonical.size(), 0);
  for (size_t i = 0; i < canonical.size(); ++i)
    if (canonical[i] != 0) out[i] = to_compact[canonical[i]];
  return out;
}

}  // namespace parvis_oracle
