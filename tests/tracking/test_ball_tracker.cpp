// BallTracker on synthetic sequences with known truth: accuracy, prediction, confirmation,
// coasting, bad input and the covariance's health.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Eigenvalues>

#include "errors.hpp"
#include "parvis/ball_tracker.hpp"
#include "parvis/reference_ball_filter.hpp"
#include "tracking_scenarios.hpp"

namespace {

using parvis::BallMeasurement;
using parvis::BallState;
using parvis::BallTracker;
using parvis_test::TruthFrame;

BallState rolling_ball(Eigen::Vector3d position, Eigen::Vector3d velocity) {
  BallState s;
  s.position_mm = position;
  s.velocity_mmps = velocity;
  return s;
}

BallState lob_ball() {
  BallState s;
  s.position_mm = {4500, -1500, 110};
  s.velocity_mmps = {-1800, 1200, 4200};
  s.in_air = true;
  return s;
}

struct Errors {
  double raw_position = 0, tracker_position = 0, tracker_velocity = 0, reference_position = 0;
};

// Runs the tracker and the reference over a sequence; errors over frames after the 10th (horizontal
// for the reference, which has no height).
Errors run(const std::vector<TruthFrame>& frames, unsigned seed, BallTracker& tracker) {
  std::mt19937 rng(seed);
  parvis::ReferenceBallFilter reference;
  std::vector<double> raw, tracked, velocity, ref;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const TruthFrame& f = frames[i];
    const BallMeasurement m = parvis_test::measure(f, rng);
    tracker.update(f.time_s, f.robot, &m, 1);
    reference.update(f.time_s, f.robot, &m);
    if (i < 10) continue;
    const parvis::BallTrack* ball = tracker.ball();
    EXPECT_NE(ball, nullptr) << i;
    if (ball == nullptr) continue;
    raw.push_back((f.robot.to_ground(m.position_mm) - f.ball.position_mm).squaredNorm());
    tracked.push_back((ball->position_mm - f.ball.position_mm).squaredNorm());
    velocity.push_back((ball->velocity_mmps - f.ball.velocity_mmps).squaredNorm());
    ref.push_back((reference.position_mm() - f.ball.position_mm.head<2>()).squaredNorm());
  }
  return {parvis_test::rms(raw), parvis_test::rms(tracked), parvis_test::rms(velocity), parvis_test::rms(ref)};
}

// The ratio of the tracker's RMS position error to the measurements', over several noise draws:
// each draw's ratio stays below `each`, their mean below `mean`. A single draw's ratio varies by
// a few percent with the noise, and by less between compilers.
void expect_error_ratio(const std::vector<TruthFrame>& frames, double each, double mean) {
  double sum = 0;
  const unsigned seeds = 8;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    BallTracker tracker;
    const Errors e = run(frames, seed, tracker);
    const double ratio = e.tracker_position / e.raw_position;
    std::printf("[ tracking ] seed %u: tracker %.2f mm, measurements %.2f mm (%.2fx), velocity %.1f mm/s\n", seed,
                e.tracker_position, e.raw_position, ratio, e.tracker_velocity);
    EXPECT_LT(ratio, each) << seed;
    EXPECT_LT(e.tracker_velocity, 100) << seed;
    EXPECT_LT(e.tracker_position, e.reference_position) << seed;
    ASSERT_NE(tracker.ball(), nullptr);
    EXPECT_FALSE(tracker.ball()->in_air);
    EXPECT_EQ(tracker.ball()->id, 1);
    sum += ratio;
  }
  EXPECT_LT(sum / seeds, mean);
}

TEST(BallTracker, RollingBallsAreTrackedToHalfTheMeasurementError) {
  const parvis::BallPhysics physics;
  expect_error_ratio(parvis_test::ball_sequence(rolling_ball({3500, -1500, 110}, {-300, 1000, 0}), 3.0, physics), 0.5,
                     0.45);
}

TEST(BallTracker, AMovingTurningObserverDoesNotMoveTheBall) {
  const parvis::BallPhysics physics;
  parvis::GroundPose start{-500, 300, 0.4};
  const parvis::GroundPose per_frame{40, 0, 0.02};  // 1.2 m/s forward, turning 0.6 rad/s
  expect_error_ratio(
      parvis_test::ball_sequence(rolling_ball({3000, 1500, 110}, {-800, -400, 0}), 3.0, physics, 30, start, per_frame),
      0.6, 0.5);
}

TEST(BallTracker, ALobIsInTheAirAndItsLandingIsPredicted) {
  const parvis::BallPhysics physics;
  const BallState start = lob_ball();
  const double touchdown = *parvis::time_to_touchdown(start, physics);
  const Eigen::Vector3d truth_landing = parvis::propagate_ball(start, touchdown - 1e-9, physics).position_mm;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    BallTracker tracker;
    const auto frames = parvis_test::ball_sequence(start, 2.5, physics);
    bool checked = false;
    for (const TruthFrame& f : frames) {
      const BallMeasurement m = parvis_test::measure(f, rng);
      tracker.update(f.time_s, f.robot, &m, 1);
      const double before_touchdown = frames.front().time_s + touchdown - f.time_s;
      if (!checked && before_touchdown <= 0.3) {
        checked = true;
        ASSERT_NE(tracker.ball(), nullptr);
        EXPECT_TRUE(tracker.ball()->in_air) << seed;
        const auto landing = tracker.landing();
        ASSERT_TRUE(landing.has_value()) << seed;
        EXPECT_LT((landing->position_mm - truth_landing).head<2>().norm(), 300) << seed;
        EXPECT_NEAR(landing->time_s, frames.front().time_s + touchdown, 0.05) << seed;
        // predict() agrees with landing() at the landing time.
        const BallState predicted = tracker.predict(landing->time_s);
        EXPECT_LT((predicted.position_mm - landing->position_mm).norm(), 1.0) << seed;
      }
    }
    EXPECT_TRUE(checked);
    // After the bounces it rolls: the same track all along.
    ASSERT_NE(tracker.ball(), nullptr);
    EXPECT_EQ(tracker.ball()->id, 1) << seed;
    EXPECT_FALSE(tracker.ball()->in_air) << seed;
  }
}

// A ball that has rolled long enough for its track to be sure of it, then is chipped into the air:
// the same track follows it into the flight (the kick's velocity uncertainty on entering the free
// model), knows it is in the air within a few frames, and predicts where it comes down.
TEST(BallTracker, ARollingBallKickedIntoALobKeepsItsTrack) {
  const parvis::BallPhysics physics;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    BallTracker tracker;
    const auto rolling_part = parvis_test::ball_sequence(rolling_ball({3000, -1000, 110}, {0, 500, 0}), 1.5, physics);
    for (const TruthFrame& f : rolling_part) {
      const BallMeasurement m = parvis_test::measure(f, rng);
      tracker.update(f.time_s, f.robot, &m, 1);
    }
    ASSERT_NE(tracker.ball(), nullptr);
    EXPECT_FALSE(tracker.ball()->in_air);
    BallState kicked = rolling_part.back().ball;
    kicked.velocity_mmps = {-1500, 800, 4000};
    kicked.in_air = true;
    auto flight = parvis_test::ball_sequence(kicked, 0.6, physics);
    int in_air_from = -1;
    for (std::size_t i = 1; i < flight.size(); ++i) {
      TruthFrame f = flight[i];
      f.time_s = rolling_part.back().time_s + (f.time_s - flight.front().time_s);
      const BallMeasurement m = parvis_test::measure(f, rng);
      tracker.update(f.time_s, f.robot, &m, 1);
      ASSERT_NE(tracker.ball(), nullptr) << seed << " frame " << i;
      EXPECT_EQ(tracker.ball()->id, 1) << seed << " frame " << i << ": the kick started a new track";
      if (in_air_from < 0 && tracker.ball()->in_air) in_air_from = static_cast<int>(i);
    }
    EXPECT_GE(in_air_from, 1) << seed;
    EXPECT_LE(in_air_from, 4) << seed;
    const auto landing = tracker.landing();
    ASSERT_TRUE(landing.has_value()) << seed;
    const double touchdown = *parvis::time_to_touchdown(kicked, physics);
    const Eigen::Vector3d truth = parvis::propagate_ball(kicked, touchdown - 1e-9, physics).position_mm;
    EXPECT_LT((landing->position_mm - truth).head<2>().norm(), 150) << seed;
  }
}

TEST(BallTracker, OneFrameFalsePositivesNeverBecomeTracks) {
  const parvis::BallPhysics physics;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> field(-6000, 6000);
  std::uniform_real_distribution<double> chance(0, 1);
  BallTracker tracker;
  const auto frames = parvis_test::ball_sequence(rolling_ball({3000, 0, 110}, {0, 600, 0}), 20.0, physics);
  int injected = 0;
  for (const TruthFrame& f : frames) {
    std::vector<BallMeasurement> ms{parvis_test::measure(f, rng)};
    while (chance(rng) < 0.3) {  // about one false ball in three frames, sometimes several
      BallMeasurement fp;
      fp.position_mm = {field(rng), field(rng), chance(rng) < 0.5 ? 110.0 : 600.0};
      fp.covariance = parvis::rgbd_ball_covariance(fp.position_mm, {0, 0, 700});
      ms.push_back(fp);
      ++injected;
    }
    tracker.update(f.time_s, f.robot, ms);
    for (std::size_t i = 0; i < tracker.track_count(); ++i)
      if (tracker.track(i).confirmed) {
        EXPECT_EQ(tracker.track(i).id, 1) << "at " << f.time_s;
      }
  }
  EXPECT_GT(injected, 150);
}

TEST(BallTracker, ABallHiddenForOneSecondIsTheSameTrackAfterwards) {
  const parvis::BallPhysics physics;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    BallTracker tracker;
    auto frames = parvis_test::ball_sequence(rolling_ball({3000, -2000, 110}, {0, 1400, 0}), 3.0, physics);
    int hidden_frames = 0;
    for (TruthFrame& f : frames) {
      const double t = f.time_s - frames.front().time_s;
      f.visible = !(t >= 1.0 && t < 2.0);
      const BallMeasurement m = parvis_test::measure(f, rng);
      tracker.update(f.time_s, f.robot, f.visible ? &m : nullptr, f.visible ? 1 : 0);
      if (!f.visible) {
        ++hidden_frames;
        ASSERT_NE(tracker.ball(), nullptr) << "coasting at " << t;
        EXPECT_LT(tracker.ball()->confidence, 1.0);
      }
    }
    EXPECT_EQ(hidden_frames, 30);
    ASSERT_NE(tracker.ball(), nullptr);
    EXPECT_EQ(tracker.ball()->id, 1) << seed;
    EXPECT_EQ(tracker.ball()->last_seen_s, frames.back().time_s);
  }
}

TEST(BallTracker, AnUnseenTrackIsDroppedAfterMaxUnseen) {
  BallTracker tracker;
  BallMeasurement m;
  m.position_mm = {2000, 0, 110};
  for (int i = 0; i < 5; ++i) tracker.update(i / 30.0, {}, &m, 1);
  ASSERT_NE(tracker.ball(), nullptr);
  double t = 4 / 30.0;
  while (tracker.ball() != nullptr && t < 10) tracker.update(t += 1 / 30.0, {}, nullptr, 0);
  EXPECT_NEAR(t - 4 / 30.0, tracker.config().max_unseen_s, 1 / 30.0 + 1e-9);
  EXPECT_EQ(tracker.track_count(), 0u);
}

TEST(BallTracker, ConfirmationTakesConfirmHitsFrames) {
  for (int hits : {1, 2, 3, 5}) {
    parvis::BallTrackerConfig config;
    config.confirm_hits = hits;
    BallTracker tracker(config);
    BallMeasurement m;
    m.position_mm = {2000, 500, 110};
    for (int i = 1; i <= hits; ++i) {
      tracker.update(i / 30.0, {}, &m, 1);
      EXPECT_EQ(tracker.ball() != nullptr, i >= hits) << hits << " " << i;
    }
  }
}

// A full table: a new measurement takes the weakest tentative slot, and is counted as dropped only
// when every slot holds a confirmed track (ball_tracker.hpp, dropped_measurements).
TEST(BallTracker, AFullTableDropsNewMeasurementsOnlyWhenEverySlotIsConfirmed) {
  parvis::BallTrackerConfig config;
  config.max_tracks = 2;
  BallTracker tracker(config);
  std::vector<BallMeasurement> two(2);
  two[0].position_mm = {2000, -1000, 110};
  two[1].position_mm = {2000, 1000, 110};
  BallMeasurement third;
  third.position_mm = {4000, 0, 110};
  std::vector<BallMeasurement> three{two[0], two[1], third};
  // Two tentative tracks, then a third measurement: it takes the slot of one of them.
  tracker.update(1.0, {}, two);
  tracker.update(1.0 + 1 / 30.0, {}, three);
  EXPECT_EQ(tracker.track_count(), 2u);
  EXPECT_EQ(tracker.dropped_measurements(), 0);
  EXPECT_EQ(tracker.track(1).id, 3);
  // Two confirmed tracks: a further new measurement takes no slot and is counted.
  tracker.reset();
  for (int i = 0; i < 3; ++i) tracker.update(2.0 + i / 30.0, {}, two);
  tracker.update(2.0 + 3 / 30.0, {}, three);
  ASSERT_EQ(tracker.track_count(), 2u);
  EXPECT_TRUE(tracker.track(0).confirmed && tracker.track(1).confirmed);
  EXPECT_EQ(tracker.dropped_measurements(), 1);
}

TEST(BallTracker, TwoBallsKeepTheirOwnTracks) {
  const parvis::BallPhysics physics;
  std::mt19937 rng(5);
  const auto a = parvis_test::ball_sequence(rolling_ball({2500, -1000, 110}, {0, 500, 0}), 2.0, physics);
  const auto b = parvis_test::ball_sequence(rolling_ball({4000, 1500, 110}, {0, -500, 0}), 2.0, physics);
  BallTracker tracker;
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::vector<BallMeasurement> ms{parvis_test::measure(a[i], rng), parvis_test::measure(b[i], rng)};
    if (i % 2) std::swap(ms[0], ms[1]);  // the order of detections means nothing
    tracker.update(a[i].time_s, a[i].robot, ms);
  }
  ASSERT_EQ(tracker.track_count(), 2u);
  EXPECT_EQ(tracker.track(0).id, 1);
  EXPECT_EQ(tracker.track(1).id, 2);
  EXPECT_LT((tracker.track(0).position_mm - a.back().ball.position_mm).norm(), 60);
  EXPECT_LT((tracker.track(1).position_mm - b.back().ball.position_mm).norm(), 60);
}

TEST(BallTracker, TheGoalLineCrossingIsPredicted) {
  const parvis::BallPhysics physics;
  const BallState start = rolling_ball({2000, 800, 110}, {2500, -300, 0});
  const Eigen::Vector2d a(6000, -1000), b(6000, 1000);
  const auto truth = parvis::ball_line_crossing(start, a, b, physics);
  ASSERT_TRUE(truth.has_value());
  std::mt19937 rng(2);
  BallTracker tracker;
  for (const TruthFrame& f : parvis_test::ball_sequence(start, 0.5, physics)) {
    const BallMeasurement m = parvis_test::measure(f, rng);
    tracker.update(f.time_s, f.robot, &m, 1);
  }
  const auto crossing = tracker.line_crossing(a, b);
  ASSERT_TRUE(crossing.has_value());
  EXPECT_NEAR(crossing->time_s, 10.0 + truth->time_s, 0.1);
  EXPECT_NEAR(crossing->position_mm.y(), truth->position_mm.y(), 100);
}

// The covariance of every track stays a covariance over long random sequences with gaps, kicks
// and clutter.
TEST(BallTracker, CovariancesStaySymmetricPositiveDefinite) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  const parvis::BallPhysics physics;
  BallTracker tracker;
  BallState truth = rolling_ball({2000, 0, 110}, {500, 500, 0});
  double t = 0;
  parvis::GroundPose robot;
  for (int frame = 0; frame < 20000; ++frame) {
    const double dt = u(rng) < 0.05 ? 0.5 * u(rng) + 1e-4 : 1.0 / 30;  // any rate, sometimes long gaps
    t += dt;
    truth = parvis::propagate_ball(truth, dt, physics);
    if (u(rng) < 0.01) {  // kicks, lobs
      truth.velocity_mmps = {4000 * (u(rng) - 0.5), 4000 * (u(rng) - 0.5), u(rng) < 0.5 ? 0 : 4000 * u(rng)};
      truth.in_air = truth.velocity_mmps.z() > 0;
    }
    if (truth.position_mm.head<2>().norm() > 6000) truth = rolling_ball({2000, 0, 110}, {-300, 200, 0});
    robot = robot.then({10 * (u(rng) - 0.3), 10 * (u(rng) - 0.5), 0.02 * (u(rng) - 0.5)});
    parvis_test::TruthFrame f;
    f.ball = truth;
    f.robot = robot;
    std::vector<BallMeasurement> ms;
    if (u(rng) < 0.8) ms.push_back(parvis_test::measure(f, rng));
    if (u(rng) < 0.1) {
      BallMeasurement fp;
      fp.position_mm = {8000 * (u(rng) - 0.5), 8000 * (u(rng) - 0.5), 110};
      ms.push_back(fp);
    }
    tracker.update(t, robot, ms);
    for (std::size_t i = 0; i < tracker.track_count(); ++i) {
      const auto& P = tracker.track(i).covariance;
      ASSERT_TRUE(P.allFinite()) << frame;
      ASSERT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-9 * P.cwiseAbs().maxCoeff()) << frame;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(P);
      ASSERT_GT(eig.eigenvalues().minCoeff(), 0) << frame;
      ASSERT_GE(tracker.track(i).free_probability, 0);
      ASSERT_LE(tracker.track(i).free_probability, 1);
    }
  }
}

// What a track looks like, to compare the state before and after a refused call.
std::vector<double> snapshot(const BallTracker& tracker) {
  std::vector<double> v{tracker.time_s(), static_cast<double>(tracker.track_count())};
  for (std::size_t i = 0; i < tracker.track_count(); ++i) {
    const auto& t = tracker.track(i);
    for (int k = 0; k < 3; ++k) v.push_back(t.position_mm[k]), v.push_back(t.velocity_mmps[k]);
    v.push_back(t.covariance.sum());
    v.push_back(t.hits);
  }
  return v;
}

TEST(BallTracker, BadInputIsRefusedAndTheStateKept) {
  BallTracker tracker;
  BallMeasurement m;
  m.position_mm = {2000, 0, 110};
  for (int i = 0; i < 4; ++i) tracker.update(1.0 + i / 30.0, {}, &m, 1);
  const auto before = snapshot(tracker);
  const double last = tracker.time_s();
  EXPECT_ERROR_WITH(tracker.update(last, {}, &m, 1), "BallTracker::update: time_s must be later than the last");
  EXPECT_ERROR_WITH(tracker.update(last - 0.1, {}, &m, 1), "time_s must be later");
  EXPECT_ERROR_WITH(tracker.update(NAN, {}, &m, 1), "time_s must be finite");
  EXPECT_ERROR_WITH(tracker.update(last + 1, {NAN, 0, 0}, &m, 1), "robot pose must be finite");
  EXPECT_ERROR_WITH(tracker.update(last + 1, {0, 0, INFINITY}, &m, 1), "robot pose must be finite");
  BallMeasurement bad = m;
  bad.position_mm.y() = NAN;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, &bad, 1), "measurements[0].position_mm is not finite");
  std::vector<BallMeasurement> two{m, m};
  two[1].covariance(0, 0) = -1;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, two), "measurements[1].covariance is not symmetric positive definite");
  two[1].covariance = Eigen::Matrix3d::Identity();
  two[1].covariance(0, 1) = 0.5;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, two), "measurements[1].covariance");
  two[1].covariance = Eigen::Matrix3d::Identity() * NAN;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, two), "measurements[1].covariance");
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, nullptr, 1), "measurements is null");
  // Values whose squares would overflow a covariance: refused, not turned into NaN state.
  bad = m;
  bad.position_mm.x() = 2e6;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, &bad, 1),
                    "measurements[0].position_mm is not finite or more than 1 km");
  bad = m;
  bad.covariance *= 1e11;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, &bad, 1), "variances up to 1e12");
  EXPECT_ERROR_WITH(tracker.update(2e9, {}, &m, 1), "time_s must be finite and within +-1e9 s");
  EXPECT_ERROR_WITH(tracker.update(last + 1, {1e10, 0, 0}, &m, 1), "robot pose must be finite and within +-1e9");
  parvis::BallTrackerConfig huge;
  huge.kick_speed_sigma_mmps = 1e200;
  EXPECT_ERROR_WITH(BallTracker{huge}, "config.kick_speed_sigma_mmps must be >= 0 and at most 1e9");
  std::vector<BallMeasurement> many(33, m);
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, many), "measurements are 33, more than config.max_measurements 32");
  EXPECT_EQ(snapshot(tracker), before);
  EXPECT_ERROR_WITH(tracker.predict(last - 1), "BallTracker::predict: time_s must be at or after");
  EXPECT_ERROR_WITH(tracker.track(7), "BallTracker::track: i is 7 but there are 1 tracks");
  // The tracker goes on normally after the refusals.
  tracker.update(last + 1.0 / 30, {}, &m, 1);
  EXPECT_EQ(tracker.ball()->hits, 5);
}

TEST(BallTracker, BadConfigIsRefusedNamingTheField) {
  parvis::BallTrackerConfig c;
  c.rolling_noise_mmps2 = -1;
  EXPECT_ERROR_WITH(BallTracker{c}, "BallTracker: config.rolling_noise_mmps2 must be > 0 and at most 1e9, got -1");
  c = {};
  c.physics.rolling_deceleration_mmps2 = -5;
  EXPECT_ERROR_WITH(BallTracker{c},
                    "BallTracker: config.physics.rolling_deceleration_mmps2 must be >= 0 and at most 1e9");
  c = {};
  c.physics.restitution = 1.5;
  EXPECT_ERROR_WITH(BallTracker{c}, "config.physics.restitution");
  c = {};
  c.free_noise_mmps2 = NAN;
  EXPECT_ERROR_WITH(BallTracker{c}, "config.free_noise_mmps2");
  c = {};
  c.max_tracks = 0;
  EXPECT_ERROR_WITH(BallTracker{c}, "config.max_tracks must be in [1, 256]");
  c = {};
  c.confirm_hits = 0;
  EXPECT_ERROR_WITH(BallTracker{c}, "config.confirm_hits");
  c = {};
  c.in_air_probability = 2;
  EXPECT_ERROR_WITH(BallTracker{c}, "config.in_air_probability");
  c = {};
  c.gate_chi2 = 0;
  EXPECT_ERROR_WITH(BallTracker{c}, "config.gate_chi2");
}

TEST(BallTracker, NoBallMeansNoPrediction) {
  BallTracker tracker;
  EXPECT_EQ(tracker.ball(), nullptr);
  EXPECT_FALSE(tracker.landing().has_value());
  EXPECT_FALSE(tracker.line_crossing({0, 0}, {1, 1}).has_value());
  EXPECT_ERROR_WITH(tracker.predict(1), "BallTracker::predict: ball there is no confirmed ball track");
}

TEST(ReferenceBallFilter, FollowsAStraightRollAndRefusesBadTime) {
  parvis::ReferenceBallFilter f;
  BallMeasurement m;
  for (int i = 0; i < 60; ++i) {
    m.position_mm = {1000 + 30.0 * i, 0, 110};  // 900 mm/s
    f.update(i / 30.0, {}, &m);
  }
  EXPECT_NEAR(f.velocity_mmps().x(), 900, 150);
  EXPECT_ERROR_WITH(f.update(1.0, {}, &m), "ReferenceBallFilter::update: time_s must be later");
  m.position_mm.x() = NAN;
  EXPECT_ERROR_WITH(f.update(5.0, {}, &m), "measurement position_mm is not finite");
}

}  // namespace
