#include "parvis/obstacle_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "parvis/error.hpp"
#include "tracking/track_table.hpp"
#include "tracking/tracking_checks.hpp"

namespace parvis {
namespace {

Eigen::Matrix4d constant_velocity(double dt) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  return F;
}

Eigen::Matrix4d white_acceleration(double q, double dt) {
  const double q2 = q * q;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2; ++i) {
    Q(i, i) = q2 * dt * dt * dt * dt / 4;
    Q(i, i + 2) = Q(i + 2, i) = q2 * dt * dt * dt / 2;
    Q(i + 2, i + 2) = q2 * dt * dt;
  }
  return Q;
}

double mahalanobis2(const ObstacleTracker::Track& t, const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  const Eigen::Matrix2d S = t.P.topLeftCorner<2, 2>() + R;
  const Eigen::Vector2d nu = z - t.x.head<2>();
  return nu.dot(S.llt().solve(nu));
}

void correct(ObstacleTracker::Track& t, const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H.leftCols<2>().setIdentity();
  const Eigen::Matrix2d S = t.P.topLeftCorner<2, 2>() + R;
  const Eigen::Matrix<double, 4, 2> K = S.llt().solve(H * t.P).transpose();
  t.x += K * (z - t.x.head<2>());
  const Eigen::Matrix4d I_KH = Eigen::Matrix4d::Identity() - K * H;
  t.P = I_KH * t.P * I_KH.transpose() + K * R * K.transpose();
  t.P = 0.5 * (t.P + t.P.transpose()).eval();
}

}  // namespace

void ObstacleTrackerConfig::validate(const char* function, const char* prefix) const {
  using detail::require_field;
  using detail::require_finite_scalar;
  require_finite_scalar(acceleration_noise_mmps2, function, prefix, "acceleration_noise_mmps2", true);
  require_finite_scalar(gate_chi2, function, prefix, "gate_chi2", true);
  require_finite_scalar(max_unseen_s, function, prefix, "max_unseen_s", false);
  require_finite_scalar(initial_speed_sigma_mmps, function, prefix, "initial_speed_sigma_mmps", true);
  require_field(confirm_hits >= 1 && confirm_hits <= 1000, function, prefix, "confirm_hits", "must be in [1, 1000]");
  require_field(tentative_misses >= 0 && tentative_misses <= 1000, function, prefix, "tentative_misses",
                "must be in [0, 1000]");
  require_field(max_tracks >= 1 && max_tracks <= 1024, function, prefix, "max_tracks", "must be in [1, 1024]");
  require_field(max_measurements >= 1 && max_measurements <= 4096, function, prefix, "max_measurements",
                "must be in [1, 4096]");
}

ObstacleTracker::ObstacleTracker(const ObstacleTrackerConfig& config) try : config_(config) {
  config_.validate("ObstacleTracker");
  tracks_.reserve(static_cast<std::size_t>(config_.max_tracks));
  z_.reserve(static_cast<std::size_t>(config_.max_measurements));
  R_.reserve(static_cast<std::size_t>(config_.max_measurements));
  pairs_.reserve(static_cast<std::size_t>(config_.max_tracks) * static_cast<std::size_t>(config_.max_measurements));
  measurement_used_.reserve(static_cast<std::size_t>(config_.max_measurements));
}
PARVIS_CATCH_OUT_OF_MEMORY("ObstacleTracker", "its track and measurement slots")

void ObstacleTracker::reset() {
  tracks_.clear();
  started_ = false;
  time_s_ = 0;
}

const ObstacleTrack& ObstacleTracker::track(std::size_t i) const {
  detail::require(i < tracks_.size(), "ObstacleTracker::track", "i", [&] {
    return "is " + std::to_string(i) + " but there are " + std::to_string(tracks_.size()) + " tracks";
  });
  return tracks_[i].out;
}

const ObstacleTrack* ObstacleTracker::find(int id) const {
  for (const Track& t : tracks_)
    if (t.out.id == id) return &t.out;
  return nullptr;
}

Eigen::Vector2d ObstacleTracker::predict(const ObstacleTrack& track, double time_s) const {
  detail::require(std::isfinite(time_s) && time_s >= time_s_, "ObstacleTracker::predict", "time_s", [&] {
    return "must be at or after the last update's " + std::to_string(time_s_) + ", got " + std::to_string(time_s);
  });
  return track.position_mm + track.velocity_mmps * (time_s - time_s_);
}

void ObstacleTracker::start_track(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double time_s, int index) {
  if (!detail::make_room(tracks_, config_.max_tracks)) {
    ++dropped_;
    return;
  }
  Track t;
  t.x << z, 0, 0;
  t.P.setZero();
  t.P.topLeftCorner<2, 2>() = R;
  t.P.bottomRightCorner<2, 2>().diagonal().setConstant(config_.initial_speed_sigma_mmps *
                                                       config_.initial_speed_sigma_mmps);
  detail::start_record(t.out, next_id_++, time_s, rules());
  t.out.last_measurement = index;
  tracks_.push_back(t);
}

detail::TrackRules ObstacleTracker::rules() const {
  return {config_.confirm_hits, config_.tentative_misses, config_.max_unseen_s};
}

void ObstacleTracker::update(double time_s, const GroundPose& robot, const ObstacleMeasurement* measurements,
                             std::size_t count) {
  constexpr const char* fn = "ObstacleTracker::update";
  detail::require_time_and_pose(time_s, started_, time_s_, robot.x_mm, robot.y_mm, robot.heading, fn);
  detail::require_measurements<2>(measurements, count, config_.max_measurements, fn);

  if (started_) {
    const double dt = time_s - time_s_;
    const Eigen::Matrix4d F = constant_velocity(dt);
    const Eigen::Matrix4d Q = white_acceleration(config_.acceleration_noise_mmps2, dt);
    for (Track& t : tracks_) {
      t.x = F * t.x;
      t.P = F * t.P * F.transpose() + Q;
      t.P = 0.5 * (t.P + t.P.transpose()).eval();
    }
  }
  started_ = true;
  time_s_ = time_s;

  const Eigen::Matrix2d rotation = robot.rotation().topLeftCorner<2, 2>();
  const Eigen::Vector2d origin(robot.x_mm, robot.y_mm);
  z_.clear();
  R_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    z_.push_back(rotation * measurements[i].position_mm + origin);
    R_.push_back(rotation * measurements[i].covariance * rotation.transpose());
  }

  pairs_.clear();
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti)
    for (std::size_t mi = 0; mi < z_.size(); ++mi) {
      const double cost = mahalanobis2(tracks_[ti], z_[mi], R_[mi]);
      if (cost < config_.gate_chi2) pairs_.push_back({cost, static_cast<int>(ti), static_cast<int>(mi)});
    }
  detail::begin_frame(tracks_);
  for (Track& t : tracks_) t.out.last_measurement = -1;
  detail::assign_cheapest_first(tracks_, pairs_, measurement_used_, z_.size(), time_s, rules(),
                                [&](Track& t, std::size_t m) {
                                  correct(t, z_[m], R_[m]);
                                  t.out.last_measurement = static_cast<int>(m);
                                });
  detail::drop_lost(tracks_, time_s, rules());
  for (std::size_t mi = 0; mi < z_.size(); ++mi)
    if (!measurement_used_[mi]) start_track(z_[mi], R_[mi], time_s, static_cast<int>(mi));
  detail::order_and_rate(tracks_, time_s, rules());
  for (Track& t : tracks_) {
    t.out.position_mm = t.x.head<2>();
    t.out.velocity_mmps = t.x.tail<2>();
    t.out.covariance = t.P;
  }
}

}  // namespace parvis
