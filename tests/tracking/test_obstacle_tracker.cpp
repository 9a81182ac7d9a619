// ObstacleTracker: ids through crossings, clutter, coasting, bad input; and the measurement models.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "errors.hpp"
#include "parvis/colour_camera.hpp"
#include "parvis/detections.hpp"
#include "parvis/obstacle_tracker.hpp"
#include "parvis/pose.hpp"
#include "parvis/tracking.hpp"

namespace {

using parvis::ObstacleMeasurement;
using parvis::ObstacleTracker;

ObstacleMeasurement seen(const Eigen::Vector2d& ground, const parvis::GroundPose& robot, std::mt19937& rng,
                         double sigma = 60) {
  std::normal_distribution<double> n(0, sigma);
  ObstacleMeasurement m;
  m.position_mm = robot.to_robot({ground.x(), ground.y(), 0}).head<2>() + Eigen::Vector2d(n(rng), n(rng));
  m.covariance = sigma * sigma * Eigen::Matrix2d::Identity();
  return m;
}

TEST(ObstacleTracker, TwoRobotsCrossingKeepTheirIds) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    ObstacleTracker tracker;
    parvis::GroundPose robot{0, 0, 0};
    // Robot A drives left to right, B right to left, 600 mm apart in x at the crossing.
    int id_a = 0, id_b = 0;
    for (int i = 0; i <= 120; ++i) {
      const double t = i / 30.0;
      const Eigen::Vector2d a(3000, -2000 + 1000 * t), b(3600, 2000 - 1000 * t);
      std::vector<ObstacleMeasurement> ms{seen(a, robot, rng), seen(b, robot, rng)};
      if (seed % 2) std::swap(ms[0], ms[1]);
      tracker.update(t, robot, ms);
      if (i == 10) {
        ASSERT_EQ(tracker.track_count(), 2u);
        for (std::size_t k = 0; k < 2; ++k) {
          const auto& tr = tracker.track(k);
          ((tr.position_mm - a).norm() < (tr.position_mm - b).norm() ? id_a : id_b) = tr.id;
        }
        ASSERT_NE(id_a, id_b);
      }
      robot = robot.then({20, 0, 0.01});  // and the observer drives and turns
    }
    const Eigen::Vector2d a_end(3000, 2000), b_end(3600, -2000);
    ASSERT_NE(tracker.find(id_a), nullptr) << seed;
    ASSERT_NE(tracker.find(id_b), nullptr) << seed;
    EXPECT_LT((tracker.find(id_a)->position_mm - a_end).norm(), 150) << seed;
    EXPECT_LT((tracker.find(id_b)->position_mm - b_end).norm(), 150) << seed;
    EXPECT_LT((tracker.find(id_a)->velocity_mmps - Eigen::Vector2d(0, 1000)).norm(), 250) << seed;
    EXPECT_EQ(tracker.track_count(), 2u) << seed;
  }
}

TEST(ObstacleTracker, ClutterMakesNoConfirmedTracksAndHiddenObstaclesCoast) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> field(-6000, 6000), chance(0, 1);
  ObstacleTracker tracker;
  int id = 0;
  for (int i = 0; i < 600; ++i) {
    const double t = i / 30.0;
    std::vector<ObstacleMeasurement> ms;
    const bool hidden = i >= 300 && i < 320;  // 0.67 s behind something
    if (!hidden) ms.push_back(seen({2500, 500}, {}, rng));
    while (chance(rng) < 0.3) {
      ObstacleMeasurement fp;
      fp.position_mm = {field(rng), field(rng)};
      ms.push_back(fp);
    }
    tracker.update(t, {}, ms);
    for (std::size_t k = 0; k < tracker.track_count(); ++k) {
      if (!tracker.track(k).confirmed) continue;
      if (id == 0) id = tracker.track(k).id;
      EXPECT_EQ(tracker.track(k).id, id) << i;
    }
  }
  EXPECT_NE(id, 0);
}

TEST(ObstacleTracker, CovariancesStaySymmetricPositiveDefinite) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  ObstacleTracker tracker;
  double t = 0;
  for (int frame = 0; frame < 10000; ++frame) {
    t += u(rng) < 0.05 ? u(rng) : 1.0 / 30;
    std::vector<ObstacleMeasurement> ms;
    for (int k = 0; k < 4; ++k)
      if (u(rng) < 0.7) ms.push_back(seen({1000.0 * k + 1000 * std::sin(t + k), 500.0 * k}, {}, rng));
    tracker.update(t, {}, ms);
    for (std::size_t k = 0; k < tracker.track_count(); ++k) {
      const Eigen::Matrix4d& P = tracker.track(k).covariance;
      ASSERT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-9 * P.cwiseAbs().maxCoeff());
      ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(P).eigenvalues().minCoeff(), 0) << frame;
    }
  }
}

TEST(ObstacleTracker, BadInputIsRefusedAndTheStateKept) {
  ObstacleTracker tracker;
  ObstacleMeasurement m;
  m.position_mm = {2000, 0};
  for (int i = 0; i < 4; ++i) tracker.update(i / 30.0, {}, &m, 1);
  const Eigen::Vector2d before = tracker.track(0).position_mm;
  const double last = tracker.time_s();
  EXPECT_ERROR_WITH(tracker.update(last, {}, &m, 1), "ObstacleTracker::update: time_s must be later");
  EXPECT_ERROR_WITH(tracker.update(last + 1, {0, NAN, 0}, &m, 1), "robot pose must be finite");
  ObstacleMeasurement bad = m;
  bad.covariance(1, 0) = 7;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, &bad, 1), "measurements[0].covariance is not symmetric");
  bad = m;
  bad.position_mm.x() = INFINITY;
  EXPECT_ERROR_WITH(tracker.update(last + 1, {}, &bad, 1), "measurements[0].position_mm is not finite");
  EXPECT_EQ(tracker.track(0).position_mm, before);
  EXPECT_EQ(tracker.time_s(), last);
  parvis::ObstacleTrackerConfig c;
  c.acceleration_noise_mmps2 = -3;
  EXPECT_ERROR_WITH(ObstacleTracker{c}, "ObstacleTracker: config.acceleration_noise_mmps2 must be > 0 and at most 1e9");
  c = {};
  c.max_unseen_s = NAN;
  EXPECT_ERROR_WITH(ObstacleTracker{c}, "config.max_unseen_s");
}

TEST(MeasurementNoise, RgbdCovarianceIsAxialAlongTheRayAndLateralAcross) {
  const parvis::RgbdNoiseModel noise;
  const Eigen::Vector3d camera(0, 0, 700), ball(3000, 1000, 110);
  const Eigen::Matrix3d C = parvis::rgbd_ball_covariance(ball, camera, noise);
  const Eigen::Vector3d ray = (ball - camera).normalized();
  const double range_m = (ball - camera).norm() / 1000;
  const double axial = noise.axial_mm + noise.axial_mm_per_m2 * range_m * range_m;
  EXPECT_NEAR(ray.dot(C * ray), axial * axial, 1e-6);
  const Eigen::Vector3d across = ray.cross(Eigen::Vector3d::UnitZ()).normalized();
  const double lateral = std::max(noise.lateral_px * range_m * 1000 / noise.focal_px, noise.axial_mm);
  EXPECT_NEAR(across.dot(C * across), lateral * lateral, 1e-6);
  EXPECT_NEAR(across.dot(C * ray), 0, 1e-6);
  // Farther means noisier.
  const Eigen::Matrix3d far = parvis::rgbd_ball_covariance({6000, 2000, 110}, camera, noise);
  EXPECT_GT(far.trace(), C.trace());
  parvis::RgbdNoiseModel bad;
  bad.focal_px = 0;
  EXPECT_ERROR_WITH(parvis::rgbd_ball_covariance(ball, camera, bad), "rgbd_ball_covariance: noise.focal_px");
  bad = {};
  bad.axial_mm = -1;
  EXPECT_ERROR_WITH(parvis::rgbd_ball_covariance(ball, camera, bad), "noise.axial_mm must be >= 0 and at most 1e9");
  EXPECT_ERROR_WITH(parvis::rgbd_ball_covariance({NAN, 0, 0}, camera, noise), "ball_robot must be finite");
}

// The colour camera's measurement covariance against Monte Carlo: pixel noise pushed through the
// camera's own ground_point().
TEST(MeasurementNoise, ColourCovarianceIsThePixelNoiseThroughTheCamera) {
  parvis::PinholeCamera pinhole;
  pinhole.width = 640;
  pinhole.height = 480;
  pinhole.fx = pinhole.fy = 500;
  pinhole.cx = 320;
  pinhole.cy = 240;
  const auto camera = parvis::ColourCamera::pinhole(pinhole, parvis::robot_from_camera(0, 0, 500, 0, 0.4f, 0));
  std::mt19937 rng(4);
  const double sigma = 1.5;
  for (const Eigen::Vector2f& px : {Eigen::Vector2f(320, 400), Eigen::Vector2f(100, 300), Eigen::Vector2f(500, 250)}) {
    const auto m = parvis::colour_ball_measurement(camera, px.x(), px.y(), 110, sigma);
    ASSERT_TRUE(m.has_value());
    std::normal_distribution<float> n(0, static_cast<float>(sigma));
    Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
    const int samples = 20000;
    const Eigen::Vector2d centre = camera.ground_point(px.x(), px.y())->cast<double>();
    EXPECT_NEAR((m->position_mm.head<2>() - centre).norm(), 0, 1e-9);
    for (int i = 0; i < samples; ++i) {
      const Eigen::Vector2d d = camera.ground_point(px.x() + n(rng), px.y() + n(rng))->cast<double>() - centre;
      sum += d * d.transpose();
    }
    const Eigen::Matrix2d mc = sum / samples;
    const Eigen::Matrix2d model = m->covariance.topLeftCorner<2, 2>();
    EXPECT_NEAR(model.trace() / mc.trace(), 1.0, 0.1) << px.transpose();
    EXPECT_NEAR(m->position_mm.z(), 110, 0);
  }
  // Above the horizon: no measurement.
  EXPECT_FALSE(parvis::colour_ball_measurement(camera, 320, 10, 110).has_value());
  EXPECT_FALSE(parvis::colour_ball_measurement(parvis::ColourCamera(), 320, 400, 110).has_value());
  EXPECT_ERROR_WITH(parvis::colour_ball_measurement(camera, 320, 400, 110, -1), "pixel_sigma must be > 0 and at most 1e9");
}

TEST(MeasurementNoise, ObstacleAndBallDetectionsBecomeMeasurements) {
  parvis::ObstacleDetection d;
  d.position = {3000, 4000};
  const ObstacleMeasurement m = parvis::obstacle_measurement(d);
  const double sigma = 60 + 25 * 5.0;
  EXPECT_NEAR(m.covariance(0, 0), sigma * sigma, 1e-9);
  EXPECT_EQ(m.position_mm, Eigen::Vector2d(3000, 4000));
  d.position.x() = NAN;
  EXPECT_ERROR_WITH(parvis::obstacle_measurement(d), "obstacle_measurement: detection.position must be finite");
  parvis::BallDetection b;
  b.robot = {2000, 100, 110};
  const parvis::BallMeasurement bm = parvis::ball_measurement(b, {0, 0, 700});
  EXPECT_EQ(bm.position_mm, Eigen::Vector3d(2000, 100, 110));
  EXPECT_EQ(bm.covariance, parvis::rgbd_ball_covariance({2000, 100, 110}, {0, 0, 700}));
}

TEST(GroundPose, ThenComposesAndFramesInvert) {
  const parvis::GroundPose p{1000, -500, 0.7};
  const Eigen::Vector3d q(300, 200, 50);
  EXPECT_LT((p.to_robot(p.to_ground(q)) - q).norm(), 1e-9);
  const parvis::GroundPose moved = p.then({100, 50, 0.2});
  // The increment's origin is the old pose's point (100, 50, 0).
  EXPECT_LT((Eigen::Vector3d(moved.x_mm, moved.y_mm, 0) - p.to_ground({100, 50, 0})).norm(), 1e-9);
  EXPECT_NEAR(moved.heading, 0.9, 1e-12);
}

}  // namespace
