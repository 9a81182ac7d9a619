// libFuzzer harness: any byte string given to Lut::deserialize either loads a table that saves back
// to the same bytes, or raises parvis::Error. Nothing else (crash, leak, UB) is acceptable.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "parvis/error.hpp"
#include "parvis/lut.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const parvis::Lut lut = parvis::Lut::deserialize(data, size);
    const std::vector<std::uint8_t> again = lut.serialize();
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  } catch (const parvis::Error&) {
  }
  return 0;
}
