#pragma once
// Whether two images share any byte: kernels that read one image while writing another refuse
// overlapping arguments instead of producing a half-updated result.

#include "parvis/image.hpp"

namespace parvis::detail {

inline bool images_overlap(const Image& a, const Image& b) {
  if (a.empty() || b.empty() || a.storage() != b.storage()) return false;
  const std::size_t a_end = a.offset() + static_cast<std::size_t>(a.height() - 1) * a.stride() + a.row_bytes();
  const std::size_t b_end = b.offset() + static_cast<std::size_t>(b.height() - 1) * b.stride() + b.row_bytes();
  return a.offset() < b_end && b.offset() < a_end;
}

}  // namespace parvis::detail
