// Simulated sequences: the closed forms against a small-step integration, the built-in tracking
// sequences as the renderer sees them, the YAML format and its errors.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <iostream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "errors.hpp"
#include "parvis/error.hpp"
#include "parvis/sim/renderer.hpp"
#include "parvis/sim/sequence.hpp"

namespace {

using namespace parvis::sim;

// ---------------------------------------------------------------------------------------------
// The numeric oracle: semi-implicit Euler steps of the same physics, touchdowns found by linear
// interpolation inside the step. Independent of the closed forms in src/sim/sequence.cpp.

struct OracleSample {
  double t;
  Eigen::Vector3d p, v;
  bool in_air;
};
struct OracleRun {
  std::vector<OracleSample> samples;  // at the requested times
  std::vector<double> contact_times;
  std::vector<Eigen::Vector3d> contact_positions;
  std::vector<bool> bounced;
};

OracleRun integrate(const Motion& m, const Object& o, const std::vector<double>& times, double dt = 1e-5) {
  OracleRun run;
  const double r = o.size.x() / 2, g = m.gravity;
  Eigen::Vector3d p = o.centre.cast<double>(), v = m.velocity.cast<double>();
  bool flying = m.kind == Motion::Kind::ballistic;
  double t = 0;
  std::size_t next = 0;
  auto record = [&] {
    while (next < times.size() && times[next] <= t + 1e-12) {
      run.samples.push_back({times[next], p, v, flying && p.z() > r + 1e-9});
      ++next;
    }
  };
  record();
  while (next < times.size()) {
    double step = dt;
    // Never step past a requested time: the samples are taken on the grid.
    if (times[next] - t < step) step = times[next] - t;
    if (flying) {
      const double vz = v.z() - g * step;
      const double z = p.z() + vz * step;
      if (z < r) {
        // The touchdown within this step, by the straight line between the two heights.
        const double f = (p.z() - r) / (p.z() - z);
        const double part = step * f;
        p.head<2>() += v.head<2>() * part;
        v.z() -= g * part;
        p.z() = r;
        t += part;
        run.contact_times.push_back(t);
        run.contact_positions.push_back(p);
        const double out = -m.restitution * v.z();
        v.head<2>() *= m.bounce_friction;
        if (out < m.min_bounce_speed) {
          flying = false;
          v.z() = 0;
        } else {
          v.z() = out;
        }
        run.bounced.push_back(flying);
        record();
        continue;
      }
      v.z() = vz;
      p += v * step;
    } else if (m.kind == Motion::Kind::linear) {
      p += v * step;
    } else {
      const double speed = v.head<2>().norm();
      if (speed > 0) {
        const double slower = std::max(0.0, speed - m.deceleration * step);
        v.head<2>() *= slower / speed;
        p.head<2>() += v.head<2>() * step;
      }
    }
    t += step;
    record();
  }
  return run;
}

std::vector<double> grid(double end, double step) {
  std::vector<double> out;
  for (int i = 0; i * step <= end + 1e-12; ++i) out.push_back(i * step);
  return out;
}

void expect_matches_oracle(const Sequence& s, const std::string& object, double pos_tol, double vel_tol) {
  const std::size_t i = s.index_of(object);
  const Motion* m = s.motion_of(i);
  ASSERT_NE(m, nullptr);
  const OracleRun run = integrate(*m, s.scene.objects[i], grid(s.duration_s, 0.01));
  for (const OracleSample& o : run.samples) {
    const ObjectState st = s.state_at(i, o.t);
    EXPECT_LT((st.position.cast<double>() - o.p).norm(), pos_tol) << s.name << " t = " << o.t;
    // The oracle's velocity is a step behind at a bounce; skip the samples next to touchdowns.
    bool near_contact = false;
    for (double c : run.contact_times) near_contact |= std::fabs(c - o.t) < 2e-3;
    if (!near_contact) {
      EXPECT_LT((st.velocity.cast<double>() - o.v).norm(), vel_tol) << s.name << " t = " << o.t;
      EXPECT_EQ(st.in_air, o.in_air) << s.name << " t = " << o.t;
    }
  }
  const std::vector<GroundContact> contacts = s.ground_contacts(i);
  ASSERT_EQ(contacts.size(), run.contact_times.size()) << s.name;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    EXPECT_NEAR(contacts[k].time, run.contact_times[k], 1e-4) << s.name << " contact " << k;
    EXPECT_LT((contacts[k].position.cast<double>() - run.contact_positions[k]).norm(), pos_tol);
    EXPECT_EQ(contacts[k].bounced, run.bounced[k]);
  }
}

Sequence one_ball(Motion::Kind kind, Eigen::Vector3f velocity, float z = 110) {
  Sequence s;
  s.name = "test";
  s.scene.objects.push_back(make_ball(2000, 500, z));
  Motion m;
  m.object = "ball";
  m.kind = kind;
  m.velocity = velocity;
  s.motions.push_back(m);
  return s;
}

TEST(SimSequence, RollingMatchesTheOracle) {
  Sequence s = one_ball(Motion::Kind::rolling, {700, -1200, 0});
  s.motions[0].deceleration = 500;  // stops at 2.78 s, inside the 3 s
  expect_matches_oracle(s, "ball", 0.1, 0.5);
  // After the stop it stands: speed / (2 decel) past the start along the direction.
  const float speed = std::hypot(700.0f, -1200.0f);
  const ObjectState end = s.state_at(0, 100);
  EXPECT_EQ(end.velocity, Eigen::Vector3f::Zero());
  EXPECT_NEAR((end.position - s.scene.objects[0].centre).norm(), speed * speed / 1000, 1e-2);
  expect_matches_oracle(tracking_sequence("rolling"), "ball", 0.1, 0.5);
  expect_matches_oracle(tracking_sequence("pass_behind_robot"), "ball", 0.1, 0.5);
}

TEST(SimSequence, BallisticWithBouncesMatchesTheOracle) {
  Sequence s = one_ball(Motion::Kind::ballistic, {800, 300, 3000}, 400);
  s.motions[0].deceleration = 300;
  s.duration_s = 4;
  expect_matches_oracle(s, "ball", 0.5, 1.0);
  expect_matches_oracle(tracking_sequence("lob"), "ball", 0.5, 1.0);
  // Linear motions too (the robots of robots_crossing).
  expect_matches_oracle(tracking_sequence("robots_crossing"), "robot_b", 0.01, 0.01);
}

TEST(SimSequence, TheLobBouncesTwiceThenRolls) {
  const Sequence s = tracking_sequence("lob");
  const std::size_t i = s.index_of("ball");
  const float r = s.scene.objects[i].size.x() / 2;
  const std::vector<GroundContact> c = s.ground_contacts(i);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_TRUE(c[0].bounced);
  EXPECT_TRUE(c[1].bounced);
  EXPECT_FALSE(c[2].bounced);
  EXPECT_LT(c.back().time, s.duration_s);
  double apex = 0;
  for (int f = 0; f < s.frame_count(); ++f) apex = std::max(apex, double{s.state_at(i, s.time_of(f)).position.z()});
  EXPECT_NEAR(apex, 1000, 30);  // ~1 m
  for (std::size_t k = 0; k < c.size(); ++k) {
    EXPECT_EQ(c[k].position.z(), r);
    if (k > 0) {
      EXPECT_GT(c[k].time, c[k - 1].time);
    }
    const ObjectState at = s.state_at(i, c[k].time);
    EXPECT_FALSE(at.in_air);
    EXPECT_LT((at.position - c[k].position).norm(), 1e-2f);
    // Between touchdowns it flies; after the last one it rolls on the ground.
    const double before = k == 0 ? c[0].time / 2 : (c[k - 1].time + c[k].time) / 2;
    EXPECT_TRUE(s.state_at(i, before).in_air);
    EXPECT_GT(s.state_at(i, before).position.z(), r);
  }
  const ObjectState rolling = s.state_at(i, (c.back().time + s.duration_s) / 2);
  EXPECT_FALSE(rolling.in_air);
  EXPECT_EQ(rolling.position.z(), r);
  EXPECT_EQ(rolling.velocity.z(), 0);
  // Objects that do not fly have no contacts.
  EXPECT_TRUE(tracking_sequence("rolling").ground_contacts(0).empty());
}

// Velocity is the derivative of position: central differences away from touchdowns.
TEST(SimSequence, VelocityIsTheDerivativeOfPosition) {
  for (const Sequence& s : tracking_sequences()) {
    for (std::size_t i = 0; i < s.scene.objects.size(); ++i) {
      const std::vector<GroundContact> contacts = s.ground_contacts(i);
      for (int f = 1; f < s.frame_count(); f += 2) {
        const double t = s.time_of(f), h = 1e-3;
        bool near = false;
        for (const GroundContact& c : contacts) near |= std::fabs(c.time - t) < 2 * h;
        if (near) continue;
        const Eigen::Vector3f d = (s.state_at(i, t + h).position - s.state_at(i, t - h).position) / float(2 * h);
        EXPECT_LT((d - s.state_at(i, t).velocity).norm(), 3.0f) << s.name << " object " << i << " t = " << t;
      }
    }
  }
}

TEST(SimSequence, FramesAndTimes) {
  Sequence s = tracking_sequence("rolling");
  EXPECT_EQ(s.frame_count(), 91);
  EXPECT_DOUBLE_EQ(s.time_of(90), 3.0);
  EXPECT_DOUBLE_EQ(s.time_of(1), 1.0 / 30);
  s.duration_s = 0.1;
  EXPECT_EQ(s.frame_count(), 4);  // 0.1 * 30 is 3.0000000000000004 or 2.9999999999999996: both give 4
  s.duration_s = 2.99;
  EXPECT_EQ(s.frame_count(), 90);
  EXPECT_ERROR_WITH(s.time_of(90), "frame");
  EXPECT_ERROR_WITH(s.time_of(-1), "frame");
  const std::vector<Sequence> all = tracking_sequences();
  ASSERT_EQ(all.size(), 6u);
  for (const Sequence& q : all) {
    EXPECT_EQ(q.rate_hz, 30) << q.name;
    EXPECT_EQ(q.duration_s, 3) << q.name;
    EXPECT_NO_THROW(q.validate()) << q.name;
  }
  EXPECT_ERROR_WITH(tracking_sequence("nope"), "'nope'");
}

TEST(SimSequence, SceneAtMovesObjectsAndTheObserver) {
  const Sequence s = tracking_sequence("observer_moving");
  const double t = 2;
  const Observer o = s.observer_at(t);
  EXPECT_FLOAT_EQ(o.x, 1000);
  EXPECT_FLOAT_EQ(o.y, 0);
  EXPECT_FLOAT_EQ(o.heading, 0.3f);
  const Scene at = s.scene_at(t);
  EXPECT_EQ(at.observer.x, o.x);
  EXPECT_EQ(at.observer.heading, o.heading);
  const std::size_t ball = s.index_of("ball"), robot = s.index_of("robot");
  EXPECT_EQ(at.objects[ball].centre, s.state_at(ball, t).position);
  EXPECT_NE(at.objects[ball].centre, s.scene.objects[ball].centre);
  EXPECT_EQ(at.objects[robot].centre, s.scene.objects[robot].centre);  // stands
  // The observer's robot frame: forward is the heading, the origin moved by the field velocity.
  const Eigen::Isometry3f pose = field_from_robot(o);
  EXPECT_LT((pose * Eigen::Vector3f(0, 0, 0) - Eigen::Vector3f(1000, 0, 0)).norm(), 1e-3f);
  EXPECT_LT((pose.linear() * Eigen::Vector3f::UnitX() - Eigen::Vector3f(std::cos(0.3f), std::sin(0.3f), 0)).norm(),
            1e-6f);
  // The renderer's truth agrees: the ball's centre in the robot frame is pose^-1 * state.
  RenderOptions opt;
  opt.colour = false;
  opt.threads = 2;
  const Frame frame = Renderer(Rig::generic(), NoiseModel{}, opt).render(at, 60);
  EXPECT_TRUE(frame.field_from_robot.isApprox(pose));
  EXPECT_LT((frame.objects[ball].centre_robot - pose.inverse() * s.state_at(ball, t).position).norm(), 1e-2f);
  // A robot turning: yaw = yaw0 + rate t.
  const Sequence c = tracking_sequence("robots_crossing");
  const std::size_t b = c.index_of("robot_b");
  EXPECT_NEAR(c.scene_at(1).objects[b].yaw, c.scene.objects[b].yaw + 0.3f, 1e-6f);
}

// The two robots' paths cross (each passes the other's line of travel) but the boxes never touch:
// their centres stay farther apart than the two half diagonals.
TEST(SimSequence, RobotsCrossWithoutColliding) {
  const Sequence s = tracking_sequence("robots_crossing");
  const std::size_t a = s.index_of("robot_a"), b = s.index_of("robot_b");
  const Eigen::Vector3f size_a = s.scene.objects[a].size, size_b = s.scene.objects[b].size;
  const float clearance = std::hypot(size_a.x(), size_a.y()) / 2 + std::hypot(size_b.x(), size_b.y()) / 2;
  auto side = [&](std::size_t mover, std::size_t other, double t) {  // which side of mover's path other is on
    const Eigen::Vector3f p0 = s.scene.objects[mover].centre, v = s.motion_of(mover)->velocity;
    const Eigen::Vector3f d = s.state_at(other, t).position - p0;
    return v.x() * d.y() - v.y() * d.x() > 0;
  };
  float closest = std::numeric_limits<float>::max();
  for (double t = 0; t <= s.duration_s; t += 1e-3)
    closest = std::min(closest, (s.state_at(a, t).position - s.state_at(b, t).position).head<2>().norm());
  EXPECT_GT(closest, clearance);
  EXPECT_NE(side(a, b, 0), side(a, b, s.duration_s));
  EXPECT_NE(side(b, a, 0), side(b, a, s.duration_s));
}

// ---------------------------------------------------------------------------------------------
// The built-in sequences as the depth camera sees them.

struct Visibility {
  std::vector<double> times;
  std::vector<std::vector<int>> pixels;  // [frame][object]
};

Visibility render_visibility(const Sequence& s, int every) {
  RenderOptions opt;
  opt.colour = false;
  opt.threads = 2;
  const Renderer renderer(Rig::generic(), NoiseModel{}, opt);
  Visibility v;
  Frame frame;
  for (int f = 0; f < s.frame_count(); f += every) {
    renderer.render(s.scene_at(s.time_of(f)), static_cast<std::uint64_t>(f), frame);
    v.times.push_back(s.time_of(f));
    std::vector<int> row;
    for (const ObjectTruth& o : frame.objects) row.push_back(o.depth_pixels);
    v.pixels.push_back(row);
  }
  return v;
}

void expect_visible(const Sequence& s, const Visibility& v, const std::string& object) {
  const std::size_t i = s.index_of(object);
  int seen = 0;
  std::string counts;
  for (const std::vector<int>& row : v.pixels) {
    seen += row[i] > 30;
    counts += std::to_string(row[i]) + " ";
  }
  EXPECT_GE(seen, 0.9 * v.pixels.size()) << s.name << " " << object << ": " << counts;
  int fewest = std::numeric_limits<int>::max();
  for (const std::vector<int>& row : v.pixels) fewest = std::min(fewest, row[i]);
  std::cout << "[ info ] " << s.name << " " << object << ": > 30 depth pixels in " << seen << " of " << v.pixels.size()
            << " frames (fewest " << fewest << ")\n";
}

TEST(SimSequence, EveryTrackedObjectIsInView) {
  for (const Sequence& s : tracking_sequences()) {
    if (s.name == "pass_behind_robot") continue;  // its own test
    const Visibility v = render_visibility(s, 3);
    for (const Object& o : s.scene.objects) expect_visible(s, v, o.name);
  }
}

TEST(SimSequence, PassBehindRobotHidesTheBallForAboutOneSecond) {
  const Sequence s = tracking_sequence("pass_behind_robot");
  const Visibility v = render_visibility(s, 1);
  const std::size_t ball = s.index_of("ball");
  expect_visible(s, v, "robot");
  double hidden = 0, first = -1, last = -1;
  for (std::size_t f = 0; f < v.times.size(); ++f) {
    if (v.pixels[f][ball] != 0) continue;
    hidden += 1 / s.rate_hz;
    if (first < 0) first = v.times[f];
    last = v.times[f];
  }
  EXPECT_GE(hidden, 0.8);
  EXPECT_LE(hidden, 1.2);
  // One hidden stretch, with the ball in view before and after it.
  EXPECT_NEAR(last - first + 1 / s.rate_hz, hidden, 1e-9);
  int before = 0, after = 0, n_before = 0, n_after = 0;
  for (std::size_t f = 0; f < v.times.size(); ++f) {
    if (v.times[f] < first - 0.2) ++n_before, before += v.pixels[f][ball] > 30;
    if (v.times[f] > last + 0.2) ++n_after, after += v.pixels[f][ball] > 30;
  }
  EXPECT_GE(n_before, 6);
  EXPECT_GE(n_after, 6);
  EXPECT_EQ(before, n_before);
  EXPECT_EQ(after, n_after);
  std::cout << "[ info ] pass_behind_robot: ball hidden " << hidden << " s (" << first << " .. " << last << " s)\n";
}

// Full frames (colour too) at the start, the middle and the end: every object is seen by both cameras
// (the colour camera's view is 83 x 53 degrees, lower than the depth camera's), except the pass
// ball in the middle of its hidden stretch.
TEST(SimSequence, EverySequenceInColourAtAFewFrames) {
  RenderOptions opt;
  opt.colour = true;
  opt.threads = 2;
  const Renderer renderer(Rig::generic(), NoiseModel{}, opt);
  Frame frame;
  double total_ms = 0;
  int frames = 0;
  for (const Sequence& s : tracking_sequences()) {
    const int n = s.frame_count();
    for (int f : {0, n / 2, n - 1}) {
      const auto start = std::chrono::steady_clock::now();
      renderer.render(s.scene_at(s.time_of(f)), static_cast<std::uint64_t>(f), frame);
      total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      ++frames;
      for (std::size_t i = 0; i < frame.objects.size(); ++i) {
        const ObjectTruth& o = frame.objects[i];
        if (s.name == "pass_behind_robot" && o.name == "ball" && f == n / 2) {
          EXPECT_EQ(o.depth_pixels, 0);
          continue;
        }
        EXPECT_GT(o.depth_pixels, 30) << s.name << " " << o.name << " frame " << f;
        EXPECT_GT(o.colour_pixels, 30) << s.name << " " << o.name << " frame " << f;
      }
    }
  }
  std::cout << "[ info ] " << frames << " full colour frames, 2 threads: " << total_ms / frames << " ms each\n";
}

TEST(SimSequence, OneFullColourFrameTime) {
  const Sequence s = tracking_sequence("lob");
  RenderOptions opt;
  opt.colour = true;
  opt.threads = 2;
  const Renderer renderer(Rig::generic(), NoiseModel{}, opt);
  Frame frame;
  renderer.render(s.scene_at(0.5), 15, frame);  // allocates the buffers
  const auto start = std::chrono::steady_clock::now();
  renderer.render(s.scene_at(0.6), 18, frame);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(frame.objects[s.index_of("ball")].colour_pixels, 30);
  std::cout << "[ info ] one 512x424 depth + 1920x1080 colour frame, 2 threads: " << ms << " ms\n";
  RecordProperty("colour_frame_ms", std::to_string(ms));
}

// ---------------------------------------------------------------------------------------------
// The YAML format.

auto motion_members(const Motion& m) {
  return std::make_tuple(m.object, m.kind, m.velocity, m.yaw_rate, m.deceleration, m.gravity, m.restitution,
                         m.bounce_friction, m.min_bounce_speed);
}

void expect_same(const Sequence& a, const Sequence& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(std::make_tuple(a.observer_motion.vx, a.observer_motion.vy, a.observer_motion.yaw_rate),
            std::make_tuple(b.observer_motion.vx, b.observer_motion.vy, b.observer_motion.yaw_rate));
  ASSERT_EQ(a.motions.size(), b.motions.size());
  for (std::size_t i = 0; i < a.motions.size(); ++i)
    EXPECT_EQ(motion_members(a.motions[i]), motion_members(b.motions[i]));
  // The scene's own round trip is exact (test_sim_scene.cpp); equal text is equal members.
  EXPECT_EQ(a.scene.to_yaml(), b.scene.to_yaml());
  ASSERT_EQ(a.scene.objects.size(), b.scene.objects.size());
  for (std::size_t i = 0; i < a.scene.objects.size(); ++i) {
    EXPECT_EQ(a.scene.objects[i].centre, b.scene.objects[i].centre);
    EXPECT_EQ(a.scene.objects[i].name, b.scene.objects[i].name);
  }
}

TEST(SimSequence, YamlRoundTripIsExactForEveryBuiltInSequence) {
  for (const Sequence& s : tracking_sequences()) {
    SCOPED_TRACE(s.name);
    expect_same(s, Sequence::parse(s.to_yaml()));
  }
  // A still scene (no motions: "motions: []") round-trips too, and stands still.
  Sequence still;
  still.name = "still";
  still.scene = default_scene();
  const Sequence back = Sequence::parse(still.to_yaml());
  expect_same(still, back);
  EXPECT_EQ(back.state_at(2, 1.5).position, still.scene.objects[2].centre);
  EXPECT_EQ(back.state_at(2, 1.5).velocity, Eigen::Vector3f::Zero());
  EXPECT_EQ(back.motion_of(2), nullptr);
  Sequence odd = tracking_sequence("lob");
  odd.rate_hz = 29.97;
  odd.duration_s = 1.0 / 3;
  odd.motions[0].restitution = 0.123456789f;
  odd.motions[0].velocity = {1.2345678f, -9876.54321f, 3333.333f};
  odd.observer_motion = {0.1f, -0.7f, 0.3333333f};
  const std::string path = testing::TempDir() + "parvis_sim_sequence.yml";
  odd.save(path);
  expect_same(odd, Sequence::load(path));
  std::remove(path.c_str());
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

// A hand-written file: the physics keys are optional, the nested scene is the scene format.
const char* minimal =
    "%YAML:1.0\n"
    "---\n"
    "format: parvis-sim-sequence\n"
    "version: 1\n"
    "name: two\n"
    "rate_hz: 30\n"
    "duration_s: 2\n"
    "observer_motion: { vx: 100, vy: 0, yaw_rate: 0.1 }\n"
    "motions:\n"
    "  - { object: ball, kind: ballistic, velocity: [500, 0, 2000] }\n"
    "  - { object: opponent, kind: linear, velocity: [0, 300, 0], yaw_rate: 0.2 }\n"
    "scene:\n"
    "  format: parvis-sim-scene\n"
    "  version: 1\n"
    "  observer: { x: 0, y: 0, heading: 0 }\n"
    "  camera_mount: { x: 0, y: 0, height: 700, yaw: 0, pitch: 0.26, roll: 0 }\n"
    "  objects:\n"
    "    - { type: ball, name: ball, centre: [2000, 0, 110], colour: [255, 100, 0] }\n"
    "    - { type: robot, name: opponent, centre: [3000, 500, 400], yaw: 1, colour: [20, 20, 20] }\n";

TEST(SimSequence, MinimalFileTakesTheDefaults) {
  const Sequence s = Sequence::parse(minimal);
  EXPECT_EQ(s.name, "two");
  ASSERT_EQ(s.motions.size(), 2u);
  EXPECT_EQ(s.motions[0].kind, Motion::Kind::ballistic);
  EXPECT_EQ(s.motions[0].gravity, Motion{}.gravity);
  EXPECT_EQ(s.motions[0].restitution, Motion{}.restitution);
  EXPECT_EQ(s.motions[1].yaw_rate, 0.2f);
  EXPECT_EQ(s.observer_motion.vx, 100);
  EXPECT_EQ(s.scene.objects.size(), 2u);
  EXPECT_EQ(s.frame_count(), 61);
  const std::string no_observer = replace(minimal, "observer_motion: { vx: 100, vy: 0, yaw_rate: 0.1 }\n", "");
  EXPECT_EQ(Sequence::parse(no_observer).observer_motion.vx, 0);
}

// The full example of docs/sim/sequences.md parses (found next to this file's source; skipped
// when the sources are not where the build saw them).
TEST(SimSequence, TheDocumentedExampleParses) {
  std::string here = __FILE__;
  const std::string path = here.substr(0, here.rfind("tests/sim/")) + "docs/sim/sequences.md";
  std::ifstream in(path);
  if (!in) GTEST_SKIP() << path << " not found";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string fence = "```yaml sequence\n";  // the fence DocSnippets loads as a sequence
  const auto begin = doc.find(fence), end = doc.find("```", begin + fence.size());
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const Sequence s = Sequence::parse(doc.substr(begin + fence.size(), end - begin - fence.size()));
  EXPECT_EQ(s.name, "lob");
  ASSERT_EQ(s.motions.size(), 1u);
  const Sequence lob = tracking_sequence("lob");
  EXPECT_EQ(motion_members(s.motions[0]), motion_members(lob.motions[0]));
  EXPECT_EQ(s.ground_contacts(0).size(), 3u);
}

TEST(SimSequence, YamlErrorsNameTheKeyPath) {
  const std::string m = minimal;
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "kind: linear", "kind: walking")), "sim sequence: 'motions[1].kind'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "yaw_rate: 0.2", "yaw_rate: 0.2, speed: 3")), "'motions[1].speed'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "velocity: [0, 300, 0]", "velocity: [0, 300]")),
                    "'motions[1].velocity'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "{ object: ball, ", "{ ")), "'motions[0].object' is missing");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "rate_hz: 30", "rate_hz: fast")), "'rate_hz' must be a number");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "rate_hz: 30\n", "")), "'rate_hz' is missing");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "duration_s: 2", "duration_s: 0")), "'duration_s'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "vx: 100,", "vx: 100, vz: 1,")), "'observer_motion.vz'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "name: two\n", "name: two\ncolor: 1\n")), "'color' is not a known key");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "version: 1\nname", "version: 2\nname")), "'version'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "format: parvis-sim-sequence", "format: parvis-sim-scene")), "'format'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "motions:\n", "motionz:\n")), "'motionz'");
  // Errors inside the nested scene carry its path.
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "[255, 100, 0]", "[256, 100, 0]")),
                    "sim sequence: 'scene.objects[0].colour'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "  observer: { x: 0, y: 0, heading: 0 }\n", "")),
                    "'scene.observer' is missing");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "  version: 1\n  observer", "  observer")), "'scene.version'");
  // Values that parse but do not validate.
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "object: opponent", "object: goalie")), "'motions[1].object'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "[500, 0, 2000] }", "[500, 0, 2000], restitution: 1 }")),
                    "'motions[0].restitution'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "[500, 0, 2000] }", "[500, 0, 2000], gravity: -1 }")),
                    "'motions[0].gravity'");
  EXPECT_ERROR_WITH(Sequence::parse(replace(m, "[500, 0, 2000] }", "[500, 0, 2000], deceleration: -5 }")),
                    "'motions[0].deceleration'");
  // Not a sequence file at all.
  EXPECT_ERROR_WITH(Sequence::parse("%YAML:1.0\n---\nmotions: [ {"), "sim sequence");
  EXPECT_ERROR_WITH(Sequence::parse(""), "sim sequence");
  EXPECT_ERROR_WITH(Sequence::parse(m.substr(0, m.find("scene:\n")) + "scene: 3\n"), "'scene' must be a map");
  EXPECT_ERROR_WITH(Sequence::load("/nonexistent/sequence.yml"), "sim::Sequence::load");
}

TEST(SimSequence, ValidationNamesTheMember) {
  const Sequence good = tracking_sequence("lob");
  auto with = [&](auto change) {
    Sequence s = good;
    change(s);
    return s;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.rate_hz = 0; }).validate(), "'rate_hz'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.rate_hz = -30; }).validate(), "'rate_hz'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.rate_hz = std::nan(""); }).validate(), "'rate_hz'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.duration_s = 0; }).validate(), "'duration_s'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.duration_s = 600.5; }).validate(), "'duration_s'");
  EXPECT_NO_THROW(with([](Sequence& s) { s.duration_s = 600; }).validate());
  EXPECT_ERROR_WITH(with([&](Sequence& s) { s.motions[0].velocity.x() = nan; }).validate(), "'motions[0].velocity'");
  EXPECT_ERROR_WITH(with([&](Sequence& s) { s.motions[0].gravity = nan; }).validate(), "'motions[0].gravity'");
  EXPECT_ERROR_WITH(with([&](Sequence& s) { s.observer_motion.yaw_rate = nan; }).validate(),
                    "'observer_motion.yaw_rate'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].deceleration = -1; }).validate(), "'motions[0].deceleration'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].gravity = -9810; }).validate(), "'motions[0].gravity'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].gravity = 0; }).validate(), "'motions[0].gravity'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].restitution = 1; }).validate(), "'motions[0].restitution'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].restitution = -0.1f; }).validate(), "'motions[0].restitution'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].bounce_friction = 1.5f; }).validate(),
                    "'motions[0].bounce_friction'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].min_bounce_speed = 0; }).validate(),
                    "'motions[0].min_bounce_speed'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].object = "goalie"; }).validate(),
                    "'motions[0].object' 'goalie' is no scene object");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions.push_back(s.motions[0]); }).validate(),
                    "'motions[1].object' 'ball' already has a motion");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.scene.objects.push_back(s.scene.objects[0]); }).validate(),
                    "'ball' names more than one scene object");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.scene.objects[0].centre.z() = 100; }).validate(), "below its radius");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.motions[0].yaw_rate = 1; }).validate(), "'motions[0].yaw_rate'");
  // A restitution near 1 with a tiny threshold would bounce without end.
  EXPECT_ERROR_WITH(with([](Sequence& s) {
                      s.motions[0].restitution = 0.999f;
                      s.motions[0].min_bounce_speed = 1e-3f;
                    }).validate(),
                    "bounces more than");
  const Sequence robots = tracking_sequence("robots_crossing");
  EXPECT_ERROR_WITH(
      [&] {
        Sequence s = robots;
        s.motions[0].kind = Motion::Kind::ballistic;
        s.validate();
      }(),
      "only a ball");
  EXPECT_ERROR_WITH(
      [&] {
        Sequence s = robots;
        s.motions[0].velocity.z() = 10;
        s.validate();
      }(),
      "'motions[0].velocity' must have z = 0");
  // The accessors check their arguments, and validate before they compute.
  EXPECT_ERROR_WITH(good.state_at(5, 0), "sim::Sequence::state_at: object_index");
  EXPECT_ERROR_WITH(good.state_at(0, -1), "sim::Sequence::state_at: t");
  EXPECT_ERROR_WITH(good.state_at(0, std::nan("")), "sim::Sequence::state_at: t");
  EXPECT_ERROR_WITH(good.scene_at(-0.1), "sim::Sequence::scene_at: t");
  EXPECT_ERROR_WITH(good.observer_at(INFINITY), "sim::Sequence::observer_at: t");
  EXPECT_ERROR_WITH(good.ground_contacts(3), "object_index");
  EXPECT_ERROR_WITH(good.index_of("goalie"), "sim::Sequence::index_of: object 'goalie'");
  EXPECT_ERROR_WITH(with([](Sequence& s) { s.rate_hz = 0; }).state_at(0, 1), "'rate_hz'");
  EXPECT_ERROR_WITH(motion_kind_from_string("flying"), "'flying'");
  EXPECT_EQ(motion_kind_from_string("rolling"), Motion::Kind::rolling);
}

}  // namespace
