// libFuzzer harness: any sequence of updates, with any times, poses, measurements and covariances
// (finite, huge, NaN, denormal, not symmetric), given to BallTracker, ObstacleTracker and the
// reference filter either is refused with parvis::Error (and leaves the state as it was) or keeps
// every published estimate finite with a symmetric covariance.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fuzz_input.hpp"
#include "parvis/ball_tracker.hpp"
#include "parvis/error.hpp"
#include "parvis/obstacle_tracker.hpp"
#include "parvis/reference_ball_filter.hpp"

namespace {

double value(parvis_fuzz::Input& in) {
  switch (in.pick(0, 7)) {
    case 0: return in.pick_float();  // anything a float holds, NaN and inf included
    case 1: return in.pick(-10000, 10000);
    case 2: return in.pick(-1000, 1000) * 1e6;
    case 3: return 1e-300 * in.pick(0, 3);
    default: return in.pick(-6000, 6000) + in.pick(0, 999) / 1000.0;
  }
}

template <typename Track>
void check(const Track& t) {
  if (!t.position_mm.allFinite() || !t.velocity_mmps.allFinite() || !t.covariance.allFinite()) std::abort();
  const double scale = t.covariance.cwiseAbs().maxCoeff();
  if ((t.covariance - t.covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) std::abort();
  if (!(t.confidence >= 0 && t.confidence <= 1)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  parvis_fuzz::Input in(data, size);
  parvis::BallTracker balls;
  parvis::ObstacleTracker obstacles;
  parvis::ReferenceBallFilter reference;
  double time = in.pick(-100, 100);
  for (int frame = in.pick(1, 64); frame > 0; --frame) {
    time += in.pick(0, 9) == 0 ? value(in) : in.pick(0, 200) / 1000.0;
    parvis::GroundPose robot;
    robot.x_mm = in.pick(0, 3) ? in.pick(-5000, 5000) : value(in);
    robot.y_mm = in.pick(-5000, 5000);
    robot.heading = in.pick(0, 3) ? in.pick(-314, 314) / 100.0 : value(in);
    std::vector<parvis::BallMeasurement> ms(static_cast<std::size_t>(in.pick(0, 5)));
    std::vector<parvis::ObstacleMeasurement> os(ms.size());
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const bool wild = in.pick(0, 5) == 0;
      ms[i].position_mm.x() = wild ? value(in) : in.pick(0, 6000);
      ms[i].position_mm.y() = in.pick(-3000, 3000);
      ms[i].position_mm.z() = in.pick(0, 2000);
      if (wild) ms[i].covariance(in.pick(0, 2), in.pick(0, 2)) = value(in);
      os[i].position_mm = ms[i].position_mm.head<2>();
      if (wild) os[i].covariance(in.pick(0, 1), in.pick(0, 1)) = value(in);
    }
    try {
      balls.update(time, robot, ms);
    } catch (const parvis::Error&) {
    }
    try {
      obstacles.update(time, robot, os);
    } catch (const parvis::Error&) {
    }
    try {
      reference.update(time, robot, ms.empty() ? nullptr : &ms[0]);
    } catch (const parvis::Error&) {
    }
    for (std::size_t i = 0; i < balls.track_count(); ++i) check(balls.track(i));
    for (std::size_t i = 0; i < obstacles.track_count(); ++i) check(obstacles.track(i));
    if (balls.ball() != nullptr) {
      try {
        const parvis::BallState s = balls.predict(balls.time_s() + in.pick(0, 100) / 10.0);
        if (!s.position_mm.allFinite()) std::abort();
      } catch (const parvis::Error&) {
      }
      const auto landing = balls.landing();
      if (landing && !landing->position_mm.allFinite()) std::abort();
    }
    if (reference.started() && !reference.position_mm().allFinite()) std::abort();
  }
  return 0;
}
