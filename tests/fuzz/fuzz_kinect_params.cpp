// libFuzzer harness: any text given to KinectV2Params::parse either yields a parameter set that
// validates and builds a registration model, or raises parvis::Error naming what was wrong.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "parvis/camera_model.hpp"
#include "parvis/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const parvis::KinectV2Params params = parvis::KinectV2Params::parse(text, "fuzz");
    const parvis::CameraModel model(params);  // validates again; must agree with the parser
    if (model.depth_width() != 512 || model.colour_width() != 1920) std::abort();
  } catch (const parvis::Error&) {
  }
  return 0;
}
