#include "parvis/ball_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "parvis/error.hpp"
#include "tracking/track_table.hpp"
#include "tracking/tracking_checks.hpp"

namespace parvis {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

constexpr int rolling = 0, free_model = 1;
// Neither model's share falls below this, so that the filter can always switch back.
constexpr double min_model_share = 1e-4;
// A rolling ball's centre keeps to its radius up to the grass and the detector's bias.
constexpr double rolling_height_sigma_mm = 5;
constexpr double rolling_vertical_speed_sigma_mmps = 20;
constexpr double two_pi_cubed = 248.05021344239853;  // (2 pi)^3

BallState as_state(const Vec6& x, bool in_air) {
  BallState s;
  s.position_mm = x.head<3>();
  s.velocity_mmps = x.tail<3>();
  s.in_air = in_air;
  return s;
}

Vec6 as_vector(const BallState& s) {
  Vec6 x;
  x << s.position_mm, s.velocity_mmps;
  return x;
}

// Discrete white-noise acceleration of standard deviation q over dt, in the axes `axes` (1 = on).
Mat6 white_acceleration(double q, double dt, const Eigen::Vector3d& axes) {
  const double q2 = q * q;
  Mat6 Q = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    Q(i, i) = q2 * dt * dt * dt * dt / 4 * axes[i];
    Q(i, i + 3) = Q(i + 3, i) = q2 * dt * dt * dt / 2 * axes[i];
    Q(i + 3, i + 3) = q2 * dt * dt * axes[i];
  }
  return Q;
}

Mat6 constant_velocity(double dt) {
  Mat6 F = Mat6::Identity();
  F.topRightCorner<3, 3>().diagonal().setConstant(dt);
  return F;
}

// A rolling ball's height and vertical speed are known, not estimated: the model sets them and
// gives them the small variance of the grass.
void pin_to_ground(BallTracker::Filter& f, double radius) {
  f.x(2) = radius;
  f.x(5) = 0;
  for (int i : {2, 5}) {
    f.P.row(i).setZero();
    f.P.col(i).setZero();
  }
  f.P(2, 2) = rolling_height_sigma_mm * rolling_height_sigma_mm;
  f.P(5, 5) = rolling_vertical_speed_sigma_mmps * rolling_vertical_speed_sigma_mmps;
}

void symmetrise(Mat6& P) { P = 0.5 * (P + P.transpose()).eval(); }

void predict_rolling(BallTracker::Filter& f, double dt, const BallTrackerConfig& c) {
  const Mat6 F = constant_velocity(dt);
  f.x = as_vector(propagate_ball(as_state(f.x, false), dt, c.physics));
  f.P = F * f.P * F.transpose() + white_acceleration(c.rolling_noise_mmps2, dt, {1, 1, 0});
  pin_to_ground(f, c.physics.radius_mm);
  symmetrise(f.P);
}

void predict_free(BallTracker::Filter& f, double dt, const BallTrackerConfig& c) {
  const BallState before = as_state(f.x, true);
  const BallState after = propagate_ball(before, dt, c.physics);
  Mat6 F = constant_velocity(dt);
  // A bounce turns the vertical speed and shortens the horizontal one: so do its errors. A ball
  // that merely rests on the ground is not bouncing, and its errors propagate freely: that is what
  // lets the model take a kick.
  const double t_contact = *time_to_touchdown(before, c.physics);
  const double vz_in = before.velocity_mmps.z() - c.physics.gravity_mmps2 * t_contact;
  if (t_contact <= dt && -vz_in >= c.physics.min_bounce_speed_mmps) {
    F.row(5) *= -c.physics.restitution;
    F.row(3) *= c.physics.bounce_friction;
    F.row(4) *= c.physics.bounce_friction;
  }
  f.x = as_vector(after);
  // Unlike the rolling model, the free one keeps its vertical uncertainty on the ground: that is
  // what lets it take a ball that leaves the ground.
  f.P = F * f.P * F.transpose() + white_acceleration(c.free_noise_mmps2, dt, {1, 1, 1});
  symmetrise(f.P);
}

// The Gaussian likelihood of an innovation and its squared Mahalanobis distance.
struct Innovation {
  Eigen::Vector3d nu;
  Eigen::Matrix3d S;
  double d2 = 0;
  double likelihood = 0;
};

Innovation innovation(const BallTracker::Filter& f, const Eigen::Vector3d& z, const Eigen::Matrix3d& R) {
  Innovation in;
  in.nu = z - f.x.head<3>();
  in.S = f.P.topLeftCorner<3, 3>() + R;
  const Eigen::LLT<Eigen::Matrix3d> llt(in.S);
  const Eigen::Vector3d w = llt.matrixL().solve(in.nu);
  in.d2 = w.squaredNorm();
  const double det = in.S.determinant();
  in.likelihood = det > 0 ? std::exp(-0.5 * in.d2) / std::sqrt(two_pi_cubed * det) : 0;
  return in;
}

// Kalman update in Joseph form, which keeps P symmetric positive definite in floating point.
void correct(BallTracker::Filter& f, const Innovation& in, const Eigen::Matrix3d& R) {
  Mat36 H = Mat36::Zero();
  H.leftCols<3>().setIdentity();
  const Eigen::Matrix<double, 6, 3> PHt = f.P * H.transpose();
  const Eigen::Matrix<double, 6, 3> K = in.S.llt().solve(PHt.transpose()).transpose();
  f.x += K * in.nu;
  const Mat6 I_KH = Mat6::Identity() - K * H;
  f.P = I_KH * f.P * I_KH.transpose() + K * R * K.transpose();
  symmetrise(f.P);
}

}  // namespace

void BallTrackerConfig::validate(const char* function, const char* prefix) const {
  using detail::require_field;
  using detail::require_finite_scalar;
  physics.validate(function, (std::string(prefix) + "physics.").c_str());
  require_finite_scalar(rolling_noise_mmps2, function, prefix, "rolling_noise_mmps2", true);
  require_finite_scalar(free_noise_mmps2, function, prefix, "free_noise_mmps2", true);
  require_finite_scalar(kick_speed_sigma_mmps, function, prefix, "kick_speed_sigma_mmps", false);
  require_finite_scalar(kick_rate_hz, function, prefix, "kick_rate_hz", false);
  require_finite_scalar(settle_rate_hz, function, prefix, "settle_rate_hz", false);
  require_finite_scalar(gate_chi2, function, prefix, "gate_chi2", true);
  require_finite_scalar(max_unseen_s, function, prefix, "max_unseen_s", false);
  require_finite_scalar(initial_speed_sigma_mmps, function, prefix, "initial_speed_sigma_mmps", true);
  require_field(in_air_probability >= 0 && in_air_probability <= 1, function, prefix, "in_air_probability",
                "must be in [0, 1]");
  require_field(confirm_hits >= 1 && confirm_hits <= 1000, function, prefix, "confirm_hits", "must be in [1, 1000]");
  require_field(tentative_misses >= 0 && tentative_misses <= 1000, function, prefix, "tentative_misses",
                "must be in [0, 1000]");
  require_field(max_tracks >= 1 && max_tracks <= 256, function, prefix, "max_tracks", "must be in [1, 256]");
  require_field(max_measurements >= 1 && max_measurements <= 4096, function, prefix, "max_measurements",
                "must be in [1, 4096]");
}

BallTracker::BallTracker(const BallTrackerConfig& config) try : config_(config) {
  config_.validate("BallTracker");
  tracks_.reserve(static_cast<std::size_t>(config_.max_tracks));
  z_.reserve(static_cast<std::size_t>(config_.max_measurements));
  R_.reserve(static_cast<std::size_t>(config_.max_measurements));
  pairs_.reserve(static_cast<std::size_t>(config_.max_tracks) * static_cast<std::size_t>(config_.max_measurements));
  measurement_used_.reserve(static_cast<std::size_t>(config_.max_measurements));
}
PARVIS_CATCH_OUT_OF_MEMORY("BallTracker", "its track and measurement slots")

void BallTracker::reset() {
  tracks_.clear();
  started_ = false;
  time_s_ = 0;
}

const BallTrack& BallTracker::track(std::size_t i) const {
  detail::require(i < tracks_.size(), "BallTracker::track", "i", [&] {
    return "is " + std::to_string(i) + " but there are " + std::to_string(tracks_.size()) + " tracks";
  });
  return tracks_[i].out;
}

void BallTracker::predict_tracks(double dt) {
  const double p_kick = 1.0 - std::exp(-config_.kick_rate_hz * dt);
  const double p_settle = 1.0 - std::exp(-config_.settle_rate_hz * dt);
  // transition[i][j]: from model i to model j over dt.
  const double transition[2][2] = {{1 - p_kick, p_kick}, {p_settle, 1 - p_settle}};
  for (Track& t : tracks_) {
    // Interacting-multiple-model mixing: each model starts from the estimates of both, weighted by
    // the chance that the ball was in that model and switched to this one.
    Filter mixed[2];
    double c[2];
    for (int j = 0; j < 2; ++j) {
      c[j] = transition[0][j] * t.mu[0] + transition[1][j] * t.mu[1];
      const double w0 = transition[0][j] * t.mu[0] / c[j], w1 = 1.0 - w0;
      mixed[j].x = w0 * t.model[0].x + w1 * t.model[1].x;
      mixed[j].P.setZero();
      const double weights[2] = {w0, w1};
      for (int i = 0; i < 2; ++i) {
        const Vec6 d = t.model[i].x - mixed[j].x;
        mixed[j].P += weights[i] * (t.model[i].P + d * d.transpose());
      }
      if (j == free_model) {
        // What came from rolling may have been kicked since: its velocity may be anything a kick gives.
        mixed[j].P.bottomRightCorner<3, 3>().diagonal().array() +=
            w0 * config_.kick_speed_sigma_mmps * config_.kick_speed_sigma_mmps;
      }
    }
    t.model[0] = mixed[0];
    t.model[1] = mixed[1];
    t.mu[0] = c[0];
    t.mu[1] = c[1];
    predict_rolling(t.model[rolling], dt, config_);
    predict_free(t.model[free_model], dt, config_);
  }
}

void BallTracker::start_track(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double time_s) {
  if (!detail::make_room(tracks_, config_.max_tracks)) {
    ++dropped_;
    return;
  }
  Track t;
  Filter f;
  f.x << z, Eigen::Vector3d::Zero();
  f.P.setZero();
  f.P.topLeftCorner<3, 3>() = R;
  f.P.bottomRightCorner<3, 3>().diagonal().setConstant(config_.initial_speed_sigma_mmps *
                                                       config_.initial_speed_sigma_mmps);
  t.model[free_model] = f;
  pin_to_ground(f, config_.physics.radius_mm);
  t.model[rolling] = f;
  // A ball first seen well above its resting height is most likely in the air.
  const double height_sigma = std::sqrt(R(2, 2)) + rolling_height_sigma_mm;
  const bool high = z.z() - config_.physics.radius_mm > 3 * height_sigma;
  t.mu[rolling] = high ? 0.1 : 0.9;
  t.mu[free_model] = 1.0 - t.mu[rolling];
  detail::start_record(t.out, next_id_++, time_s, rules());
  tracks_.push_back(t);
}

void BallTracker::publish(Track& t) const {
  BallTrack& o = t.out;
  Vec6 x = t.mu[0] * t.model[0].x + t.mu[1] * t.model[1].x;
  Mat6 P = Mat6::Zero();
  for (int i = 0; i < 2; ++i) {
    const Vec6 d = t.model[i].x - x;
    P += t.mu[i] * (t.model[i].P + d * d.transpose());
  }
  symmetrise(P);
  o.position_mm = x.head<3>();
  o.velocity_mmps = x.tail<3>();
  o.covariance = P;
  o.free_probability = t.mu[free_model];
  const Filter& f = t.model[free_model];
  const double height = f.x(2) - config_.physics.radius_mm;
  const double height_sigma = std::sqrt(std::max(0.0, f.P(2, 2)));
  o.in_air = o.free_probability > config_.in_air_probability &&
             (height > 2 * height_sigma + rolling_height_sigma_mm || f.x(5) > config_.physics.min_bounce_speed_mmps);
}

void BallTracker::update(double time_s, const GroundPose& robot, const BallMeasurement* measurements,
                         std::size_t count) {
  constexpr const char* fn = "BallTracker::update";
  // Every check first: a refused call leaves the tracker as it was.
  detail::require_time_and_pose(time_s, started_, time_s_, robot.x_mm, robot.y_mm, robot.heading, fn);
  detail::require_measurements<3>(measurements, count, config_.max_measurements, fn);

  const double dt = started_ ? time_s - time_s_ : 0.0;
  if (started_) predict_tracks(dt);
  started_ = true;
  time_s_ = time_s;

  const Eigen::Matrix3d rotation = robot.rotation();
  z_.clear();
  R_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    z_.push_back(robot.to_ground(measurements[i].position_mm));
    R_.push_back(rotation * measurements[i].covariance * rotation.transpose());
  }

  // Gated pairs: the cost is the smaller Mahalanobis distance of the two models.
  pairs_.clear();
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    for (std::size_t mi = 0; mi < z_.size(); ++mi) {
      double cost = innovation(tracks_[ti].model[0], z_[mi], R_[mi]).d2;
      cost = std::min(cost, innovation(tracks_[ti].model[1], z_[mi], R_[mi]).d2);
      if (cost < config_.gate_chi2) pairs_.push_back({cost, static_cast<int>(ti), static_cast<int>(mi)});
    }
  }
  detail::begin_frame(tracks_);
  detail::assign_cheapest_first(tracks_, pairs_, measurement_used_, z_.size(), time_s, rules(),
                                [&](Track& t, std::size_t m) { correct_track(t, z_[m], R_[m]); });
  detail::drop_lost(tracks_, time_s, rules());
  for (std::size_t mi = 0; mi < z_.size(); ++mi)
    if (!measurement_used_[mi]) start_track(z_[mi], R_[mi], time_s);
  detail::order_and_rate(tracks_, time_s, rules());
  for (Track& t : tracks_) publish(t);
}

void BallTracker::correct_track(Track& t, const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const {
  double likelihood[2];
  for (int m = 0; m < 2; ++m) {
    const Innovation in = innovation(t.model[m], z, R);
    likelihood[m] = in.likelihood;
    correct(t.model[m], in, R);
  }
  pin_to_ground(t.model[rolling], config_.physics.radius_mm);
  // Each model's share by the likelihood of the measurement under it.
  const double total = likelihood[0] * t.mu[0] + likelihood[1] * t.mu[1];
  if (total > 0 && std::isfinite(total)) t.mu[0] = likelihood[0] * t.mu[0] / total;
  t.mu[0] = std::clamp(t.mu[0], min_model_share, 1.0 - min_model_share);
  t.mu[1] = 1.0 - t.mu[0];
}

detail::TrackRules BallTracker::rules() const {
  return {config_.confirm_hits, config_.tentative_misses, config_.max_unseen_s};
}

const BallTracker::Track* BallTracker::best() const {
  const Track* best = nullptr;
  for (const Track& t : tracks_)
    if (t.out.confirmed && (best == nullptr || t.out.confidence > best->out.confidence)) best = &t;
  return best;
}

const BallTrack* BallTracker::ball() const {
  const Track* t = best();
  return t ? &t->out : nullptr;
}

BallState BallTracker::predict(double time_s) const {
  constexpr const char* fn = "BallTracker::predict";
  const Track* t = best();
  detail::require(t != nullptr, fn, "ball", "there is no confirmed ball track");
  detail::require(std::isfinite(time_s) && time_s >= time_s_, fn, "time_s", [&] {
    return "must be at or after the last update's " + std::to_string(time_s_) + ", got " + std::to_string(time_s);
  });
  const int m = t->out.in_air ? free_model : rolling;
  return propagate_ball(as_state(t->model[m].x, t->out.in_air), time_s - time_s_, config_.physics);
}

std::optional<BallLanding> BallTracker::landing() const {
  const Track* t = best();
  if (t == nullptr || !t->out.in_air) return std::nullopt;
  const BallState s = as_state(t->model[free_model].x, true);
  const std::optional<double> dt = time_to_touchdown(s, config_.physics);
  if (!dt) return std::nullopt;
  BallLanding landing;
  landing.time_s = time_s_ + *dt;
  landing.position_mm = s.position_mm + s.velocity_mmps * *dt;
  landing.position_mm.z() = config_.physics.radius_mm;
  return landing;
}

std::optional<BallLineCrossing> BallTracker::line_crossing(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                                           double horizon_s) const {
  detail::require(a.allFinite() && b.allFinite(), "BallTracker::line_crossing", "a, b", "must be finite");
  const Track* t = best();
  if (t == nullptr) return std::nullopt;
  const int m = t->out.in_air ? free_model : rolling;
  std::optional<BallLineCrossing> crossing =
      ball_line_crossing(as_state(t->model[m].x, t->out.in_air), a, b, config_.physics, horizon_s);
  if (crossing) crossing->time_s += time_s_;
  return crossing;
}

}  // namespace parvis
