#pragma once
// How a ball moves, in closed form: flight under gravity, bounces that keep a share of the vertical
// and horizontal speed, then rolling at constant deceleration (rolling friction) until it stops.
// The ball tracker predicts with it, and a caller can ask it where a ball in a given state will
// be, land, or cross a line. Ground-fixed frame with z up and the ground at z = 0, mm and seconds.

#include <optional>

#include <Eigen/Core>

namespace parvis {

struct BallPhysics {
  double radius_mm = 110;  // the centre of a ball on the ground is this high
  double gravity_mmps2 = 9810;
  double rolling_deceleration_mmps2 = 400;  // rolling friction on artificial grass: about 0.3-0.6 m/s^2
  double restitution = 0.6;                 // share of the vertical speed a bounce keeps, in [0, 1)
  double bounce_friction = 0.9;             // share of the horizontal speed a bounce keeps, in [0, 1]
                                            // (an impact at min_bounce_speed_mmps or more downwards)
  double min_bounce_speed_mmps = 500;       // a bounce slower than this upwards ends the flight: it rolls

  // Throws parvis::Error "<function>: <prefix><field> ..." for a value out of its range or not finite
  // (radius, gravity and min_bounce_speed must be > 0, deceleration >= 0).
  void validate(const char* function, const char* prefix = "physics.") const;
};

struct BallState {
  Eigen::Vector3d position_mm{0, 0, 110};
  Eigen::Vector3d velocity_mmps{0, 0, 0};
  // In flight (gravity acts, the next ground contact bounces); otherwise rolling: the centre stays
  // at the radius and the vertical speed is 0 whatever position_mm.z() and velocity_mmps.z() say.
  bool in_air = false;
};

// The state `dt_s` seconds later (dt_s >= 0). A ball in the air below its radius is put back on
// the ground at its radius first.
BallState propagate_ball(const BallState& state, double dt_s, const BallPhysics& physics);

// Seconds until a ball in the air next touches the ground (its centre at the radius, moving down);
// empty for a rolling ball.
std::optional<double> time_to_touchdown(const BallState& state, const BallPhysics& physics);

struct BallLineCrossing {
  Eigen::Vector3d position_mm{0, 0, 0};  // where the ball's centre passes over the line
  double time_s = 0;                     // seconds from the state's time
};

// Where and when the ball's ground track crosses the segment from `a` to `b` (ground x, y, mm):
// the ground track of a ball is a straight ray (bounces and friction change its speed, never its
// direction), so this is exact. Empty when the ray misses the segment, the ball stops before it,
// it is not moving, or it would get there only after horizon_s.
std::optional<BallLineCrossing> ball_line_crossing(const BallState& state, const Eigen::Vector2d& a,
                                                   const Eigen::Vector2d& b, const BallPhysics& physics,
                                                   double horizon_s = 10.0);

}  // namespace parvis
