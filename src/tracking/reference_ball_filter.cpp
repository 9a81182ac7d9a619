#include "parvis/reference_ball_filter.hpp"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "parvis/error.hpp"
#include "tracking/tracking_checks.hpp"

namespace parvis {
namespace {
// Seed 003's constants, in its units (metres, per frame update).
constexpr double process_noise = 1e-4;
constexpr double measurement_noise = 1e-1;
}  // namespace

void ReferenceBallFilter::update(double time_s, const GroundPose& robot, const BallMeasurement* measurement) {
  constexpr const char* fn = "ReferenceBallFilter::update";
  detail::require_time_and_pose(time_s, started_, time_s_, robot.x_mm, robot.y_mm, robot.heading, fn);
  detail::require(measurement == nullptr || detail::plausible_position(measurement->position_mm), fn, "measurement",
                  "position_mm is not finite or more than 1 km from the robot");
  if (!started_) {
    if (measurement == nullptr) return;  // nothing to start from
    const Eigen::Vector3d z = robot.to_ground(measurement->position_mm) / 1000.0;
    x_ << z.x(), z.y(), 0, 0;
    P_.setIdentity();
    time_s_ = time_s;
    started_ = true;
    return;
  }
  const double dt = time_s - time_s_;
  time_s_ = time_s;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + process_noise * Eigen::Matrix4d::Identity();
  if (measurement == nullptr) return;
  const Eigen::Vector2d z = (robot.to_ground(measurement->position_mm) / 1000.0).head<2>();
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H.leftCols<2>().setIdentity();
  const Eigen::Matrix2d S = H * P_ * H.transpose() + measurement_noise * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = P_ * H.transpose() * S.inverse();
  x_ += K * (z - H * x_);
  P_ = (Eigen::Matrix4d::Identity() - K * H) * P_;
}

Eigen::Vector2d ReferenceBallFilter::predict_mm(double time_s) const {
  return (x_.head<2>() + x_.tail<2>() * (time_s - time_s_)) * 1000.0;
}

}  // namespace parvis
