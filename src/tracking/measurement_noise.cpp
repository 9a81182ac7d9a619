// The ground pose's frame changes and the sensor models that turn detections into measurements.
#include <cmath>

#include <Eigen/Geometry>

#include "parvis/colour_camera.hpp"
#include "parvis/detections.hpp"
#include "parvis/error.hpp"
#include "parvis/tracking.hpp"
#include "tracking/tracking_checks.hpp"

namespace parvis {

GroundPose GroundPose::then(const GroundPose& increment) const {
  const double c = std::cos(heading), s = std::sin(heading);
  GroundPose out;
  out.x_mm = x_mm + c * increment.x_mm - s * increment.y_mm;
  out.y_mm = y_mm + s * increment.x_mm + c * increment.y_mm;
  out.heading = std::remainder(heading + increment.heading, 2 * M_PI);
  return out;
}

Eigen::Matrix3d GroundPose::rotation() const { return Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).matrix(); }

Eigen::Vector3d GroundPose::to_ground(const Eigen::Vector3d& robot_point) const {
  return rotation() * robot_point + Eigen::Vector3d(x_mm, y_mm, 0);
}

Eigen::Vector3d GroundPose::to_robot(const Eigen::Vector3d& ground_point) const {
  return rotation().transpose() * (ground_point - Eigen::Vector3d(x_mm, y_mm, 0));
}

void RgbdNoiseModel::validate(const char* function, const char* prefix) const {
  detail::require_finite_scalar(axial_mm, function, prefix, "axial_mm", false);
  detail::require_finite_scalar(axial_mm_per_m2, function, prefix, "axial_mm_per_m2", false);
  detail::require_finite_scalar(lateral_px, function, prefix, "lateral_px", false);
  detail::require_finite_scalar(focal_px, function, prefix, "focal_px", true);
  detail::require_field(axial_mm > 0 || axial_mm_per_m2 > 0, function, prefix, "axial_mm",
                        "and axial_mm_per_m2 must not both be 0 (a measurement needs some noise)");
  detail::require_field(lateral_px > 0 || axial_mm > 0, function, prefix, "lateral_px",
                        "and axial_mm must not both be 0 (a measurement needs some noise across the ray)");
}

Eigen::Matrix3d rgbd_ball_covariance(const Eigen::Vector3d& ball_robot, const Eigen::Vector3d& camera_robot,
                                     const RgbdNoiseModel& noise) {
  constexpr const char* fn = "rgbd_ball_covariance";
  noise.validate(fn);
  detail::require(ball_robot.allFinite(), fn, "ball_robot", "must be finite");
  detail::require(camera_robot.allFinite(), fn, "camera_robot", "must be finite");
  const Eigen::Vector3d ray = ball_robot - camera_robot;
  const double range = ray.norm();
  const double range_m = range / 1000.0;
  const double axial = noise.axial_mm + noise.axial_mm_per_m2 * range_m * range_m;
  // The lateral error never falls below the axial floor: the centroid of a handful of pixels at
  // close range is no better than the detector's own scatter.
  const double lateral = std::max(noise.lateral_px * range / noise.focal_px, noise.axial_mm);
  const Eigen::Vector3d axis = range > 1e-9 ? Eigen::Vector3d(ray / range) : Eigen::Vector3d::UnitX();
  const Eigen::Matrix3d along = axis * axis.transpose();
  return axial * axial * along + lateral * lateral * (Eigen::Matrix3d::Identity() - along);
}

BallMeasurement ball_measurement(const BallDetection& detection, const Eigen::Vector3d& camera_robot,
                                 const RgbdNoiseModel& noise) {
  BallMeasurement m;
  m.position_mm = detection.robot.cast<double>();
  m.covariance = rgbd_ball_covariance(m.position_mm, camera_robot, noise);
  if (detection.pixels > 0 && detection.expected_pixels > detection.pixels) {
    // The centre's offset grows faster than the hidden share: a ball half hidden is off by about a
    // quarter of its diameter, a sliver by nearly half of it. Hence the square.
    const double ratio = static_cast<double>(detection.expected_pixels) / static_cast<double>(detection.pixels);
    const double scale = std::min(100.0, ratio * ratio);
    m.covariance *= scale * scale;
  }
  return m;
}

std::optional<BallMeasurement> colour_ball_measurement(const ColourCamera& camera, float x_px, float y_px,
                                                       double ball_radius_mm, double pixel_sigma,
                                                       double height_sigma_mm) {
  constexpr const char* fn = "colour_ball_measurement";
  detail::require(std::isfinite(x_px) && std::isfinite(y_px), fn, "x_px, y_px", "must be finite");
  detail::require_finite_scalar(ball_radius_mm, fn, "", "ball_radius_mm", true);
  detail::require_finite_scalar(pixel_sigma, fn, "", "pixel_sigma", true);
  detail::require_finite_scalar(height_sigma_mm, fn, "", "height_sigma_mm", true);
  const std::optional<Eigen::Vector2f> centre = camera.ground_point(x_px, y_px);
  if (!centre) return std::nullopt;
  // The model's local Jacobian by central differences of one pixel.
  constexpr float h = 1.0f;
  Eigen::Matrix2d J;
  for (int axis = 0; axis < 2; ++axis) {
    const float dx = axis == 0 ? h : 0.0f, dy = axis == 1 ? h : 0.0f;
    const auto plus = camera.ground_point(x_px + dx, y_px + dy);
    const auto minus = camera.ground_point(x_px - dx, y_px - dy);
    if (!plus || !minus) return std::nullopt;
    J.col(axis) = (*plus - *minus).cast<double>() / (2.0 * h);
  }
  if (!(J.cwiseAbs().maxCoeff() < 10000.0)) return std::nullopt;  // at the horizon
  BallMeasurement m;
  m.position_mm << centre->cast<double>(), ball_radius_mm;
  m.covariance.setZero();
  // The pixel noise through the Jacobian, plus 0.1 mm in every direction: J J^T alone is singular
  // where the model's Jacobian is (a radial model along the tangent at the mirror's centre).
  constexpr double floor_mm = 0.1;
  m.covariance.topLeftCorner<2, 2>() =
      pixel_sigma * pixel_sigma * J * J.transpose() + floor_mm * floor_mm * Eigen::Matrix2d::Identity();
  m.covariance(2, 2) = height_sigma_mm * height_sigma_mm;
  return m;
}

void ObstacleNoiseModel::validate(const char* function, const char* prefix) const {
  detail::require_finite_scalar(base_mm, function, prefix, "base_mm", true);
  detail::require_finite_scalar(per_m_mm, function, prefix, "per_m_mm", false);
}

ObstacleMeasurement obstacle_measurement(const ObstacleDetection& detection, const ObstacleNoiseModel& noise) {
  constexpr const char* fn = "obstacle_measurement";
  noise.validate(fn);
  detail::require(detection.position.allFinite(), fn, "detection.position", "must be finite");
  ObstacleMeasurement m;
  m.position_mm = detection.position.cast<double>();
  const double sigma = noise.base_mm + noise.per_m_mm * m.position_mm.norm() / 1000.0;
  m.covariance = sigma * sigma * Eigen::Matrix2d::Identity();
  return m;
}

}  // namespace parvis
