// ball_motion.hpp's closed forms against a small-step integration of the same physics written here.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "errors.hpp"
#include "parvis/ball_motion.hpp"

namespace {

using parvis::BallPhysics;
using parvis::BallState;

// Semi-implicit Euler at 10 us: gravity in flight, the bounce rule when the centre reaches the
// radius going down, then rolling friction along the velocity until the ball stops.
BallState integrate(BallState s, double duration, const BallPhysics& ph) {
  const double h = 1e-5;
  const int steps = static_cast<int>(std::lround(duration / h));
  if (s.in_air && s.position_mm.z() < ph.radius_mm) s.position_mm.z() = ph.radius_mm;
  for (int i = 0; i < steps; ++i) {
    if (s.in_air) {
      const double vz0 = s.velocity_mmps.z();
      s.velocity_mmps.z() -= ph.gravity_mmps2 * h;
      s.position_mm += h * Eigen::Vector3d(s.velocity_mmps.x(), s.velocity_mmps.y(), 0.5 * (vz0 + s.velocity_mmps.z()));
      if (s.position_mm.z() <= ph.radius_mm && s.velocity_mmps.z() < 0) {
        s.position_mm.z() = ph.radius_mm;
        const double up = -ph.restitution * s.velocity_mmps.z();
        if (-s.velocity_mmps.z() >= ph.min_bounce_speed_mmps) s.velocity_mmps.head<2>() *= ph.bounce_friction;
        if (up < ph.min_bounce_speed_mmps) {
          s.in_air = false;
          s.velocity_mmps.z() = 0;
        } else {
          s.velocity_mmps.z() = up;
        }
      }
    } else {
      s.position_mm.z() = ph.radius_mm;
      s.velocity_mmps.z() = 0;
      const double speed = s.velocity_mmps.head<2>().norm();
      if (speed > 0) {
        const double new_speed = std::max(0.0, speed - ph.rolling_deceleration_mmps2 * h);
        const Eigen::Vector2d v_mid = s.velocity_mmps.head<2>() * (0.5 * (speed + new_speed) / speed);
        s.position_mm.head<2>() += v_mid * h;
        s.velocity_mmps.head<2>() *= new_speed / speed;
      }
    }
  }
  return s;
}

BallState lob() {
  BallState s;
  s.position_mm = {0, 0, 110};
  s.velocity_mmps = {3000, 1000, 4000};
  s.in_air = true;
  return s;
}

TEST(BallMotion, RollingSlowsToAStopAlongAStraightLine) {
  BallPhysics ph;
  BallState s;
  s.velocity_mmps = {1500, -800, 0};
  for (double t : {0.0, 0.5, 1.7, 3.0, 4.25, 8.0}) {
    const BallState closed = parvis::propagate_ball(s, t, ph);
    const BallState numeric = integrate(s, t, ph);
    EXPECT_NEAR((closed.position_mm - numeric.position_mm).norm(), 0, 0.5) << t;
    EXPECT_NEAR((closed.velocity_mmps - numeric.velocity_mmps).norm(), 0, 0.5) << t;
  }
  // It stops after speed / deceleration, at speed^2 / (2 deceleration) from where it started.
  const double speed = s.velocity_mmps.norm();
  const BallState stopped = parvis::propagate_ball(s, 100, ph);
  EXPECT_NEAR((stopped.position_mm - s.position_mm).norm(), speed * speed / (2 * ph.rolling_deceleration_mmps2), 1e-6);
  EXPECT_EQ(stopped.velocity_mmps.norm(), 0);
}

TEST(BallMotion, ALobFliesBouncesAndRollsAsTheIntegrationDoes) {
  BallPhysics ph;
  const BallState start = lob();
  for (double t = 0; t < 4.0; t += 0.0937) {
    const BallState closed = parvis::propagate_ball(start, t, ph);
    const BallState numeric = integrate(start, t, ph);
    EXPECT_EQ(closed.in_air, numeric.in_air) << t;
    EXPECT_NEAR((closed.position_mm - numeric.position_mm).norm(), 0, 2.0) << t;
    EXPECT_NEAR((closed.velocity_mmps - numeric.velocity_mmps).norm(), 0, 2.0) << t;
  }
}

TEST(BallMotion, StepsComposeLikeOneLongStep) {
  BallPhysics ph;
  BallState stepped = lob();
  for (int i = 0; i < 90; ++i) stepped = parvis::propagate_ball(stepped, 1.0 / 30, ph);
  const BallState whole = parvis::propagate_ball(lob(), 3.0, ph);
  EXPECT_NEAR((stepped.position_mm - whole.position_mm).norm(), 0, 1e-6);
  EXPECT_EQ(stepped.in_air, whole.in_air);
}

TEST(BallMotion, TouchdownIsWhereTheFlightMeetsTheGround) {
  BallPhysics ph;
  const BallState start = lob();
  const auto t = parvis::time_to_touchdown(start, ph);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2 * 4000 / ph.gravity_mmps2, 1e-12);
  const BallState just_before = parvis::propagate_ball(start, *t - 1e-6, ph);
  EXPECT_NEAR(just_before.position_mm.z(), ph.radius_mm, 0.01);
  EXPECT_TRUE(just_before.in_air);
  BallState rolling;
  EXPECT_FALSE(parvis::time_to_touchdown(rolling, ph).has_value());
}

TEST(BallMotion, LineCrossingMatchesTheStateAtThatTime) {
  BallPhysics ph;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int crossings = 0;
  for (int trial = 0; trial < 200; ++trial) {
    BallState s;
    s.position_mm = {u(rng) * 3000, u(rng) * 3000, 110};
    s.velocity_mmps = {u(rng) * 4000, u(rng) * 4000, trial % 2 ? 3000 + 2000 * u(rng) : 0};
    s.in_air = trial % 2 == 1;
    const Eigen::Vector2d a(4000, -2000), b(4000, 2000);  // a goal line at x = 4 m
    const auto crossing = parvis::ball_line_crossing(s, a, b, ph);
    // The oracle: the first integration step whose x passes 4000 with |y| <= 2000.
    BallState walk = s;
    double found = -1;
    for (double t = 0; t < 10; t += 1e-3) {
      const BallState next = integrate(walk, 1e-3, ph);
      if ((walk.position_mm.x() - 4000) * (next.position_mm.x() - 4000) <= 0 &&
          walk.position_mm.x() != next.position_mm.x()) {
        if (std::abs(next.position_mm.y()) <= 2000) found = t;
        break;
      }
      walk = next;
    }
    if (found < 0) {
      if (crossing) {
        EXPECT_GT(std::abs(crossing->position_mm.y()), 1995) << trial;  // grazing the segment's end
      }
      continue;
    }
    ASSERT_TRUE(crossing.has_value()) << trial;
    ++crossings;
    EXPECT_NEAR(crossing->time_s, found, 2e-3) << trial;
    EXPECT_NEAR(crossing->position_mm.x(), 4000, 1e-6) << trial;
  }
  EXPECT_GT(crossings, 10);
}

TEST(BallMotion, BadPhysicsIsRefusedNamingTheField) {
  BallPhysics ph;
  ph.rolling_deceleration_mmps2 = -1;
  EXPECT_ERROR_WITH(ph.validate("f"), "f: physics.rolling_deceleration_mmps2 must be >= 0 and at most 1e9");
  ph = {};
  ph.restitution = 1;
  EXPECT_ERROR_WITH(ph.validate("f"), "physics.restitution must be in [0, 1)");
  ph = {};
  ph.gravity_mmps2 = NAN;
  EXPECT_ERROR_WITH(ph.validate("f"), "physics.gravity_mmps2");
  ph = {};
  ph.min_bounce_speed_mmps = 0;
  EXPECT_ERROR_WITH(ph.validate("f"), "physics.min_bounce_speed_mmps");
}

}  // namespace
