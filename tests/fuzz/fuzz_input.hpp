#pragma once
// Turns a fuzzer's byte string into bounded choices; once the bytes run out every choice is its minimum.
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace parvis_fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  int pick(int lo, int hi) {
    const unsigned span = static_cast<unsigned>(hi - lo) + 1;
    return lo + static_cast<int>(next16() % span);
  }
  template <typename T>
  T pick_of(std::initializer_list<T> options) {
    return options.begin()[pick(0, static_cast<int>(options.size()) - 1)];
  }
  float pick_float() {
    std::uint32_t bits = static_cast<std::uint32_t>(next16()) << 16 | next16();
    float value;
    __builtin_memcpy(&value, &bits, 4);
    return value;
  }
  void fill(std::vector<std::uint8_t>& bytes) {
    for (auto& b : bytes) b = at_ < size_ ? data_[at_++] : static_cast<std::uint8_t>(at_++ * 131u);
  }

 private:
  unsigned next16() {
    unsigned v = 0;
    for (int i = 0; i < 2; ++i) v = v << 8 | (at_ < size_ ? data_[at_++] : 0u);
    return v;
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace parvis_fuzz
