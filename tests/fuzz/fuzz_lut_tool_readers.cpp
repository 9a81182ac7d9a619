// libFuzzer harness: any text through parvis_lut's readers of box files, Bit-Bots colour spaces and
// YOLO labels (examples/lut_tool/). Each either returns what it promises (boxes in range; YOLO
// boxes with sizes >= 0 that clip to pixels inside any image) or throws parvis::Error naming file and line;
// any other exception, a crash or a hang is a finding.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "lut_tool/bitbots_yaml.hpp"
#include "lut_tool/boxes.hpp"
#include "lut_tool/yolo.hpp"
#include "parvis/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const auto space : {parvis_lut::BoxSpace::hsv, parvis_lut::BoxSpace::yuv}) {
    try {
      for (const auto& c : parvis_lut::parse_boxes(text, "fuzz.yaml", space))
        for (const auto& b : c.boxes)
          for (int v : b)
            if (v < 0 || v > 255) std::abort();  // a value out of every channel's range got through
    } catch (const parvis::Error&) {
    }
  }
  try {
    parvis_lut::parse_bitbots_colours(text, "fuzz.yaml");
  } catch (const parvis::Error&) {
  }
  try {
    for (const auto& b : parvis_lut::parse_yolo_labels(text, "fuzz.txt")) {
      if (b.id < 0 || !(b.w >= 0) || !(b.h >= 0)) std::abort();  // the reader promises these
      // Any box, however far outside the image, clips to pixels inside it.
      const auto r = parvis_lut::pixel_rect(b, 608, 800);
      if (r.x0 < 0 || r.y0 < 0 || r.x1 > 608 || r.y1 > 800) std::abort();
    }
  } catch (const parvis::Error&) {
  }
  return 0;
}
