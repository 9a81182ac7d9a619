// pipeline/<ball|obstacles|both|both_from_host>/<variant>/512x424 on the rendered default scene: both backends,
// per stage (counters, ms per frame) and whole, beside a memcpy of the frame's input bytes
// (depth + colour).
#include <map>

#include "eval/scene_lut.hpp"
#include "support/bench_support.hpp"
#include "parvis/opencv.hpp"
#include "parvis/perception.hpp"
#include "parvis/sim/renderer.hpp"

namespace {

struct Scene {
  parvis::sim::Frame frame;
  parvis::CameraModel model;
};

const Scene& scene() {
  static const Scene s = [] {
    const parvis::sim::Renderer renderer;
    return Scene{renderer.render(parvis::sim::default_scene(), 0), parvis::sim::camera_model(renderer.rig())};
  }();
  return s;
}

// both_from_host: Perception::process on the host buffers, as a robot's capture loop calls it.
enum class Part { ball, obstacles, both, both_from_host };

void run(benchmark::State& state, const std::string& backend, Part part) {
  const auto& ex = parvis_bench::executor(backend);
  const Scene& s = scene();
  parvis::PerceptionConfig config;
  config.profile = false;
  parvis::Perception perception(ex, s.model, parvis_examples::scene_lut(), s.frame.robot_from_depth, config);
  const parvis::Image depth = ex.upload(parvis::host_view(s.frame.depth));
  const parvis::Image colour = ex.upload(parvis::host_view(s.frame.colour));
  // The single pipelines run from their own plans, fed by a registration with the fused LUT, as
  // Perception feeds them.
  const parvis::Lut table = parvis_examples::scene_lut();
  const parvis::DeviceLut lut(ex, table);
  parvis::RegistrationPlan registration(ex, s.model, config.registration);
  parvis::BallDetectorConfig ball_config;
  ball_config.class_bits = static_cast<std::uint8_t>(1u << table.class_index("ball"));
  parvis::BallDetector balls(ex, s.model.depth_width(), s.model.depth_height(), s.model.depth_camera().fx, ball_config);
  parvis::ObstacleDetector obstacles(ex);
  const Eigen::Isometry3f pose = s.frame.robot_from_depth;
  auto frame = [&] {
    if (part == Part::both) {
      perception.process(depth, colour);
      return;
    }
    if (part == Part::both_from_host) {
      perception.process(parvis::host_view(s.frame.depth), parvis::host_view(s.frame.colour));
      return;
    }
    registration.run(depth, colour, lut);
    if (part == Part::ball)
      balls.detect(registration.class_mask(), registration.point_cloud(), pose);
    else
      obstacles.detect(registration.point_cloud(), pose);
  };
  frame();
  std::map<std::string, double> stage_ms;
  parvis::StageTimer timer(ex);
  std::vector<parvis::StageTiming> timings;
  for (auto _ : state) {
    timer.start();
    frame();
    timer.stop();
    timer.take(timings);
    for (const auto& t : timings) stage_ms[t.stage] += t.milliseconds;
  }
  for (const auto& [stage, ms] : stage_ms)
    state.counters[stage] = benchmark::Counter(ms / static_cast<double>(state.iterations()));
}

const bool registered = [] {
  const std::string size = "/" + parvis_bench::kinect_depth.name();
  for (const auto& backend : parvis_bench::backends()) {
    parvis_bench::add("pipeline/ball/" + backend + size,
                      [backend](benchmark::State& s) { run(s, backend, Part::ball); });
    parvis_bench::add("pipeline/obstacles/" + backend + size,
                      [backend](benchmark::State& s) { run(s, backend, Part::obstacles); });
    parvis_bench::add("pipeline/both/" + backend + size,
                      [backend](benchmark::State& s) { run(s, backend, Part::both); });
    parvis_bench::add("pipeline/both_from_host/" + backend + size,
                      [backend](benchmark::State& s) { run(s, backend, Part::both_from_host); });
  }
  // The frame's input: 512x424 float depth and a 1920x1080 BGR colour image.
  parvis_bench::add_memcpy("pipeline/both/memcpy" + size, 512 * 424 * 4 + 1920 * 1080 * 3);
  return true;
}();

}  // namespace
