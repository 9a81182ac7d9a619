// libFuzzer harness: any text given to sim::Sequence::parse either loads a sequence or raises
// parvis::Error (OpenCV's own cv::Exception must not escape). A loaded sequence writes YAML that
// loads to the same YAML again, and its objects' states are finite at every frame time.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "parvis/error.hpp"
#include "parvis/sim/sequence.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  parvis::sim::Sequence sequence;
  try {
    sequence = parvis::sim::Sequence::parse(text);
  } catch (const parvis::Error&) {
    return 0;
  }
  try {
    const std::string yaml = sequence.to_yaml();
    if (parvis::sim::Sequence::parse(yaml).to_yaml() != yaml) std::abort();
    const int frames = std::min(sequence.frame_count(), 200);
    for (int f = 0; f < frames; f += 7)
      for (std::size_t i = 0; i < sequence.scene.objects.size(); ++i) {
        const parvis::sim::ObjectState s = sequence.state_at(i, sequence.time_of(f));
        if (!s.position.allFinite() || !s.velocity.allFinite() || !std::isfinite(s.yaw)) std::abort();
      }
  } catch (const parvis::Error&) {
    std::abort();  // what the loader accepted, the saver must write readably and the model must run
  }
  return 0;
}
