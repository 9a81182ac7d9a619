#pragma once
// The ball filter of seed 003 (an omnidirectional MSL robot), kept as a reference so that what
// BallTracker gains can be measured: one constant-velocity Kalman filter over the ground position
// (x, y, vx, vy) in metres, process noise 1e-4 and measurement noise 1e-1 on the diagonals as that
// robot sets them, every measurement taken (no gate, no confirmation, no model of the air), started
// at the first measurement with unit covariance. It works in the same ground-fixed frame and takes
// the same measurements as BallTracker, so that the comparison is of the filters alone.

#include <Eigen/Core>

#include "parvis/tracking.hpp"

namespace parvis {

class ReferenceBallFilter {
 public:
  // Predicts to time_s (which must advance, as for BallTracker::update) and, when `measurement` is
  // not null, corrects with it. Raises parvis::Error for a time that does not advance or a
  // non-finite pose or measurement, and then keeps its state.
  void update(double time_s, const GroundPose& robot, const BallMeasurement* measurement);

  bool started() const { return started_; }
  Eigen::Vector2d position_mm() const { return x_.head<2>() * 1000.0; }
  Eigen::Vector2d velocity_mmps() const { return x_.tail<2>() * 1000.0; }
  Eigen::Vector2d predict_mm(double time_s) const;  // constant velocity from the last update

 private:
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
  double time_s_ = 0;
  bool started_ = false;
};

}  // namespace parvis
