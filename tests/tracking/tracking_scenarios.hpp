#pragma once
// Synthetic ball sequences for the tracker tests: a true path (ball_motion.hpp, itself checked
// against an integration in test_ball_motion.cpp), seen from a robot at 30 Hz with noise drawn from
// each measurement's own covariance.
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include "parvis/ball_motion.hpp"
#include "parvis/tracking.hpp"

namespace parvis_test {

struct TruthFrame {
  double time_s = 0;
  parvis::BallState ball;    // ground frame
  parvis::GroundPose robot;  // the observer
  bool visible = true;
};

inline std::vector<TruthFrame> ball_sequence(const parvis::BallState& start, double duration_s,
                                             const parvis::BallPhysics& physics, double rate_hz = 30,
                                             parvis::GroundPose robot = {}, parvis::GroundPose robot_per_frame = {}) {
  std::vector<TruthFrame> frames;
  const int n = static_cast<int>(std::floor(duration_s * rate_hz)) + 1;
  for (int i = 0; i < n; ++i) {
    TruthFrame f;
    f.time_s = 10.0 + i / rate_hz;  // any clock: not starting at 0 is part of the test
    f.ball = parvis::propagate_ball(start, i / rate_hz, physics);
    f.robot = robot;
    frames.push_back(f);
    robot = robot.then(robot_per_frame);
  }
  return frames;
}

// The measurement of a frame: the true centre in the robot frame plus noise of the RGB-D model's
// covariance (camera 700 mm above the robot's origin).
inline parvis::BallMeasurement measure(const TruthFrame& f, std::mt19937& rng,
                                       const parvis::RgbdNoiseModel& noise = {}) {
  const Eigen::Vector3d camera(0, 0, 700);
  parvis::BallMeasurement m;
  const Eigen::Vector3d truth = f.robot.to_robot(f.ball.position_mm);
  m.covariance = parvis::rgbd_ball_covariance(truth, camera, noise);
  std::normal_distribution<double> n01(0, 1);
  const Eigen::Vector3d w(n01(rng), n01(rng), n01(rng));
  m.position_mm = truth + Eigen::LLT<Eigen::Matrix3d>(m.covariance).matrixL() * w;
  return m;
}

inline double rms(const std::vector<double>& squares) {
  double sum = 0;
  for (double s : squares) sum += s;
  return squares.empty() ? 0 : std::sqrt(sum / static_cast<double>(squares.size()));
}

}  // namespace parvis_test
