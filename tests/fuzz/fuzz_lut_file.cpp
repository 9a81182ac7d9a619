// libFuzzer harness: any byte string given to Lut::deserialize either loads a table that saves back
// to the same bytes, or raises parvis::Error. Nothing else (crash, leak, UB) is acceptable. Each
// input is tried as it is and with its last four bytes replaced by the right CRC-32, so that the
// checks after the checksum (class bits, reserved bytes) are reached too.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "parvis/error.hpp"
#include "parvis/lut.hpp"

namespace {

void check(const std::uint8_t* data, std::size_t size) {
  try {
    const parvis::Lut lut = parvis::Lut::deserialize(data, size);
    const std::vector<std::uint8_t> again = lut.serialize();
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  } catch (const parvis::Error&) {
  }
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check(data, size);
  if (size >= 4) {
    std::vector<std::uint8_t> sealed(data, data + size);
    const std::uint32_t crc = crc32(sealed.data(), size - 4);
    for (int i = 0; i < 4; ++i)
      sealed[size - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
    check(sealed.data(), sealed.size());
  }
  return 0;
}
