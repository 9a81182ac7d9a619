// libFuzzer harness: any text given to PerceptionConfig::parse either yields a configuration whose
// values are all inside their documented ranges, or raises parvis::Error (OpenCV's own
// cv::Exception must not escape).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "parvis/error.hpp"
#include "parvis/perception.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const parvis::PerceptionConfig c = parvis::PerceptionConfig::parse(text, "fuzz");
    const auto& r = c.registration;
    if (!(r.min_depth_mm <= r.max_depth_mm) || !std::isfinite(c.ball.diameter_mm) || c.ball.min_pixels < 1 ||
        c.ball.min_area_ratio > c.ball.max_area_ratio || c.obstacles.grid.bands() != 3 || c.obstacles.min_cells < 1)
      std::abort();
  } catch (const parvis::Error&) {
  }
  return 0;
}
