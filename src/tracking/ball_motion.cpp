#include "parvis/ball_motion.hpp"

#include <cmath>
#include <limits>

#include "parvis/error.hpp"
#include "tracking/tracking_checks.hpp"

namespace parvis {
namespace {

// A bounce sequence ends because each bounce loses at least (1 - restitution) of the vertical
// speed and stops below min_bounce_speed; the cap only guards against restitution = 1 - 1e-16.
constexpr int max_bounces = 256;

double horizontal_speed(const Eigen::Vector3d& v) { return std::hypot(v.x(), v.y()); }

// Rolling for dt: the speed falls by the deceleration until the ball stops, along a fixed direction.
void roll(BallState& s, double dt, const BallPhysics& physics) {
  s.position_mm.z() = physics.radius_mm;
  s.velocity_mmps.z() = 0;
  const double speed = horizontal_speed(s.velocity_mmps);
  const double a = physics.rolling_deceleration_mmps2;
  if (speed <= 0) return;
  const double t = a > 0 ? std::min(dt, speed / a) : dt;
  const double distance = speed * t - 0.5 * a * t * t;
  const double new_speed = std::max(0.0, speed - a * t);
  const Eigen::Vector2d direction = s.velocity_mmps.head<2>() / speed;
  s.position_mm.head<2>() += direction * distance;
  s.velocity_mmps.head<2>() = direction * new_speed;
}

// The ball's centre above its resting height, never below 0 (a flight that starts under the radius
// starts on the ground).
double height_above_rest(const BallState& s, const BallPhysics& physics) {
  return std::max(0.0, s.position_mm.z() - physics.radius_mm);
}

double flight_time_to_ground(const BallState& s, const BallPhysics& physics) {
  const double g = physics.gravity_mmps2, vz = s.velocity_mmps.z();
  return (vz + std::sqrt(vz * vz + 2.0 * g * height_above_rest(s, physics))) / g;
}

// The ball at its next ground contact, after the bounce: in the air again or rolling.
void bounce(BallState& s, double t_contact, const BallPhysics& physics) {
  s.position_mm.head<2>() += s.velocity_mmps.head<2>() * t_contact;
  s.position_mm.z() = physics.radius_mm;
  const double vz_in = s.velocity_mmps.z() - physics.gravity_mmps2 * t_contact;
  const double vz_out = -physics.restitution * vz_in;
  // A ball that merely settles onto the ground (a rolling ball, or the end of a flight) does not
  // strike it: only a real impact costs horizontal speed.
  if (-vz_in >= physics.min_bounce_speed_mmps) s.velocity_mmps.head<2>() *= physics.bounce_friction;
  if (vz_out < physics.min_bounce_speed_mmps) {
    s.velocity_mmps.z() = 0;
    s.in_air = false;
  } else {
    s.velocity_mmps.z() = vz_out;
  }
}

void fly(BallState& s, double t, const BallPhysics& physics) {
  s.position_mm += s.velocity_mmps * t;
  s.position_mm.z() -= 0.5 * physics.gravity_mmps2 * t * t;
  s.velocity_mmps.z() -= physics.gravity_mmps2 * t;
}

}  // namespace

void BallPhysics::validate(const char* function, const char* prefix) const {
  using detail::require_field;
  using detail::require_finite_scalar;
  require_finite_scalar(radius_mm, function, prefix, "radius_mm", true);
  require_finite_scalar(gravity_mmps2, function, prefix, "gravity_mmps2", true);
  require_finite_scalar(rolling_deceleration_mmps2, function, prefix, "rolling_deceleration_mmps2", false);
  require_field(restitution >= 0 && restitution < 1, function, prefix, "restitution", "must be in [0, 1)");
  require_field(bounce_friction >= 0 && bounce_friction <= 1, function, prefix, "bounce_friction", "must be in [0, 1]");
  require_finite_scalar(min_bounce_speed_mmps, function, prefix, "min_bounce_speed_mmps", true);
}

BallState propagate_ball(const BallState& state, double dt_s, const BallPhysics& physics) {
  BallState s = state;
  if (s.in_air) s.position_mm.z() = std::max(s.position_mm.z(), physics.radius_mm);
  double left = std::max(0.0, dt_s);
  for (int bounces = 0; s.in_air && bounces < max_bounces; ++bounces) {
    const double t_contact = flight_time_to_ground(s, physics);
    if (left < t_contact) {
      fly(s, left, physics);
      return s;
    }
    bounce(s, t_contact, physics);
    left -= t_contact;
  }
  s.in_air = false;
  roll(s, left, physics);
  return s;
}

std::optional<double> time_to_touchdown(const BallState& state, const BallPhysics& physics) {
  if (!state.in_air) return std::nullopt;
  return flight_time_to_ground(state, physics);
}

std::optional<BallLineCrossing> ball_line_crossing(const BallState& state, const Eigen::Vector2d& a,
                                                   const Eigen::Vector2d& b, const BallPhysics& physics,
                                                   double horizon_s) {
  double speed = horizontal_speed(state.velocity_mmps);
  if (!(speed > 1e-9)) return std::nullopt;
  const Eigen::Vector2d p = state.position_mm.head<2>();
  const Eigen::Vector2d d = state.velocity_mmps.head<2>() / speed;
  // p + s d = a + u (b - a): two equations in s (distance along the ray) and u (along the segment).
  const Eigen::Vector2d e = b - a;
  const double denominator = d.x() * (-e.y()) - d.y() * (-e.x());
  if (std::abs(denominator) < 1e-12) return std::nullopt;  // parallel to the line
  const Eigen::Vector2d r = a - p;
  const double s = (r.x() * (-e.y()) - r.y() * (-e.x())) / denominator;
  const double u = (d.x() * r.y() - d.y() * r.x()) / denominator;
  if (s < 0 || u < 0 || u > 1) return std::nullopt;

  // Walk the flights at constant horizontal speed, then the roll, to the time at distance s.
  BallState walk = state;
  if (walk.in_air) walk.position_mm.z() = std::max(walk.position_mm.z(), physics.radius_mm);
  double remaining = s, elapsed = 0;
  for (int bounces = 0; walk.in_air && bounces < max_bounces; ++bounces) {
    const double t_contact = flight_time_to_ground(walk, physics);
    if (speed * t_contact >= remaining) {
      elapsed += remaining / speed;
      remaining = 0;
      break;
    }
    remaining -= speed * t_contact;
    elapsed += t_contact;
    bounce(walk, t_contact, physics);
    speed = horizontal_speed(walk.velocity_mmps);
    if (!(speed > 1e-9)) return std::nullopt;
  }
  if (remaining > 0) {
    const double a_roll = physics.rolling_deceleration_mmps2;
    if (a_roll > 0) {
      const double discriminant = speed * speed - 2.0 * a_roll * remaining;
      if (discriminant < 0) return std::nullopt;  // it stops first
      elapsed += (speed - std::sqrt(discriminant)) / a_roll;
    } else {
      elapsed += remaining / speed;
    }
  }
  if (!(elapsed <= horizon_s)) return std::nullopt;
  BallLineCrossing crossing;
  crossing.time_s = elapsed;
  crossing.position_mm = propagate_ball(state, elapsed, physics).position_mm;
  return crossing;
}

}  // namespace parvis
