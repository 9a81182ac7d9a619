// Both pipelines end to end on simulated frames with known answers, on every backend; the
// configuration file's validation; per-stage timings; the debug panel's layout.
#include <cmath>

#include <gtest/gtest.h>

#include "eval/scene_lut.hpp"
#include "backends.hpp"
#include "errors.hpp"
#include "parvis/debug_view.hpp"
#include "parvis/error.hpp"
#include "parvis/opencv.hpp"
#include "parvis/perception.hpp"
#include "parvis/sim/renderer.hpp"

namespace {

using parvis::Detections;
using parvis::PerceptionConfig;

struct Rendered {
  parvis::sim::Frame frame;
  parvis::CameraModel model;
};

const Rendered& default_frame() {
  static const Rendered rendered = [] {
    const parvis::sim::Renderer renderer;
    return Rendered{renderer.render(parvis::sim::default_scene(), 0), parvis::sim::camera_model(renderer.rig())};
  }();
  return rendered;
}

Detections detect(const parvis::Executor& ex, const Rendered& r, PerceptionConfig config = {}) {
  parvis::Perception perception(ex, r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth, config);
  perception.set_field_pose(r.frame.field_from_robot);
  return perception.process(parvis::host_view(r.frame.depth), parvis::host_view(r.frame.colour));
}

const parvis::sim::ObjectTruth& truth(const std::string& name) {
  for (const auto& o : default_frame().frame.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

class PerceptionTest : public parvis_test::BackendTest {};

TEST_P(PerceptionTest, DefaultSceneGivesEveryFieldObjectAndNothingElse) {
  const Detections d = detect(ex(), default_frame());
  ASSERT_EQ(d.balls.size(), 2u);
  ASSERT_EQ(d.obstacles.size(), 3u);
  const auto& ground = truth("ball_ground");
  const auto& air = truth("ball_air");
  for (const auto& b : d.balls) {
    const bool is_air = (b.robot - air.centre_robot).norm() < (b.robot - ground.centre_robot).norm();
    const auto& t = is_air ? air : ground;
    EXPECT_LT((b.robot - t.centre_robot).norm(), 40.0f) << t.name;
    EXPECT_EQ(b.in_air, is_air) << t.name;
    EXPECT_FALSE(b.above_camera);
    EXPECT_GT(b.score, 0.8f);
  }
  int robots = 0, tall = 0;
  for (const auto& o : d.obstacles) {
    double best = 1e9;
    std::string name;
    for (const char* candidate : {"robot_magenta", "robot_cyan", "person"}) {
      const double e = (o.position - truth(candidate).centre_robot.head<2>()).norm();
      if (e < best) best = e, name = candidate;
    }
    EXPECT_LT(best, 120.0) << name;
    EXPECT_EQ(o.kind, name == "person" ? parvis::ObstacleKind::tall_obstacle : parvis::ObstacleKind::robot) << name;
    robots += o.kind == parvis::ObstacleKind::robot;
    tall += o.kind == parvis::ObstacleKind::tall_obstacle;
  }
  EXPECT_EQ(robots, 2);
  EXPECT_EQ(tall, 1);
}

TEST_P(PerceptionTest, BallAboveTheCameraIsReportedWithItsHeight) {
  parvis::sim::Scene scene;
  scene.objects.push_back(parvis::sim::make_ball(2500, 300, 900));  // centre 0.9 m up, camera at 0.7 m
  scene.mount.pitch = -0.1f;                                        // looking slightly up
  const parvis::sim::Renderer renderer;
  const Rendered r{renderer.render(scene, 3), parvis::sim::camera_model(renderer.rig())};
  const Detections d = detect(ex(), r);
  ASSERT_EQ(d.balls.size(), 1u);
  EXPECT_TRUE(d.balls[0].above_camera);
  EXPECT_TRUE(d.balls[0].in_air);
  EXPECT_NEAR(d.balls[0].height, 900.0f, 30.0f);
}

TEST_P(PerceptionTest, KinectV2FactoryModelOnMirroredFramesEndToEnd) {
  // Rig::kinect_v2() renders libfreenect2-style mirrored frames; camera_model() gives the factory
  // model (SPEC 1a), whose cloud is mirrored too: the detections must still land on the truth.
  const parvis::sim::Renderer renderer(parvis::sim::Rig::kinect_v2());
  const Rendered r{renderer.render(parvis::sim::default_scene(), 0), parvis::sim::camera_model(renderer.rig())};
  ASSERT_TRUE(r.model.is_kinect_v2());
  const Detections d = detect(ex(), r);
  ASSERT_EQ(d.balls.size(), 2u);
  for (const auto& b : d.balls) {
    const auto& t = b.in_air ? truth("ball_air") : truth("ball_ground");
    EXPECT_LT((b.robot - t.centre_robot).norm(), 60.0f) << t.name;
  }
  ASSERT_EQ(d.obstacles.size(), 3u);
  for (const auto& o : d.obstacles) {
    double best = 1e9;
    for (const char* candidate : {"robot_magenta", "robot_cyan", "person"})
      best = std::min(best, static_cast<double>((o.position - truth(candidate).centre_robot.head<2>()).norm()));
    EXPECT_LT(best, 150.0);
  }
}

TEST_P(PerceptionTest, EveryStageIsTimed) {
  const Detections d = detect(ex(), default_frame());
  ASSERT_FALSE(d.stages.empty());
  bool registration = false, ccl = false, histogram = false;
  for (const auto& s : d.stages) {
    registration |= s.stage.rfind("registration", 0) == 0;
    ccl |= s.stage.rfind("ccl", 0) == 0;
    histogram |= s.stage.rfind("height_hist", 0) == 0;
    EXPECT_GE(s.milliseconds, 0.0);
  }
  EXPECT_TRUE(registration && ccl && histogram);
  PerceptionConfig quiet;
  quiet.profile = false;
  EXPECT_TRUE(detect(ex(), default_frame(), quiet).stages.empty());
}

// Host buffers (read in place on the CPU backend, uploaded on OpenCL) give exactly the detections
// of device images, also when the host rows are padded (a window of a larger cv::Mat), and the
// host memory is left as it was.
TEST_P(PerceptionTest, HostBuffersGiveTheDetectionsOfDeviceImages) {
  const Rendered& r = default_frame();
  PerceptionConfig config;
  config.profile = false;
  config.registration.colour_format = parvis::PixelFormat::bgr8;
  parvis::Perception from_host(ex(), r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth, config);
  parvis::Perception from_device(ex(), r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth, config);
  cv::Mat depth_store(r.frame.depth.rows + 3, r.frame.depth.cols + 5, r.frame.depth.type(), cv::Scalar(0));
  cv::Mat colour_store(r.frame.colour.rows + 2, r.frame.colour.cols + 7, r.frame.colour.type(), cv::Scalar(0));
  const cv::Mat depth = depth_store(cv::Rect(3, 1, r.frame.depth.cols, r.frame.depth.rows));
  const cv::Mat colour = colour_store(cv::Rect(5, 2, r.frame.colour.cols, r.frame.colour.rows));
  r.frame.depth.copyTo(depth);
  r.frame.colour.copyTo(colour);
  const cv::Mat depth_before = depth_store.clone(), colour_before = colour_store.clone();
  const parvis::Image depth_image = ex().upload(parvis::host_view(r.frame.depth));
  const parvis::Image colour_image = ex().upload(parvis::host_view(r.frame.colour));
  for (int frame = 0; frame < 2; ++frame) {
    const Detections a = from_host.process(parvis::host_view(depth), parvis::host_view(colour));
    const Detections& b = from_device.process(depth_image, colour_image);
    ASSERT_EQ(a.balls.size(), b.balls.size());
    ASSERT_GE(a.balls.size(), 2u);
    for (std::size_t i = 0; i < a.balls.size(); ++i) {
      EXPECT_EQ(a.balls[i].pixels, b.balls[i].pixels);
      EXPECT_EQ(a.balls[i].robot, b.balls[i].robot);
    }
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
    for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
      EXPECT_EQ(a.obstacles[i].points, b.obstacles[i].points);
      EXPECT_EQ(a.obstacles[i].position, b.obstacles[i].position);
    }
  }
  EXPECT_EQ(cv::norm(depth_store, depth_before, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(colour_store, colour_before, cv::NORM_INF), 0.0);
}

TEST_P(PerceptionTest, WrongFramesAreErrors) {
  const Rendered& r = default_frame();
  parvis::Perception perception(ex(), r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth);
  cv::Mat small(100, 100, CV_32FC1, cv::Scalar(1000));
  EXPECT_THROW(perception.process(parvis::host_view(small), parvis::host_view(r.frame.colour)), parvis::Error);
  cv::Mat rgbx(1080, 1920, CV_8UC4, cv::Scalar(0));
  EXPECT_THROW(perception.process(parvis::host_view(r.frame.depth), parvis::host_view(rgbx)), parvis::Error);
  Eigen::Isometry3f bad = Eigen::Isometry3f::Identity();
  bad.translation().x() = std::nanf("");
  EXPECT_THROW(perception.set_pose(bad), parvis::Error);
  PerceptionConfig wrong_class;
  wrong_class.ball_classes = {"basketball"};
  EXPECT_THROW(parvis::Perception(ex(), r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth, wrong_class),
               parvis::Error);
}

// The panel's layout as debug_view.hpp promises it.
constexpr int tile_w = 512, tile_h = 488, title_h = 24, picture_h = 424, footer_h = 40;
const cv::Vec3b strip_colour(48, 48, 48), title_ink(255, 255, 255), ball_ink(0, 0, 255), robot_marker(255, 0, 255);

int count(const cv::Mat& picture, const cv::Rect& area, const cv::Vec3b& colour) {
  const cv::Rect r = area & cv::Rect(0, 0, picture.cols, picture.rows);
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) n += picture.at<cv::Vec3b>(y, x) == colour;
  return n;
}

cv::Rect tile_rect(int index) { return {(index % 4) * tile_w, (index / 4) * tile_h, tile_w, tile_h}; }

// The promises of the panel's layout that hold for any frame.
void expect_debug_layout(const cv::Mat& panel) {
  ASSERT_EQ(panel.type(), CV_8UC3);
  ASSERT_EQ(panel.cols, 4 * tile_w);
  ASSERT_EQ(panel.rows, 2 * tile_h);
  for (int t = 0; t < 8; ++t) {
    const cv::Rect strip(tile_rect(t).x, tile_rect(t).y, tile_w, title_h);
    const int background = count(panel, strip, strip_colour), ink = count(panel, strip, title_ink);
    EXPECT_EQ(background + ink, strip.area()) << "tile " << t << ": the title strip holds picture pixels";
    EXPECT_GT(ink, 50) << "tile " << t << " has no title";
  }
}

// Where a depth pixel lands on the registered-colour tile.
cv::Point2d on_colour_tile(const Eigen::Vector2d& pixel, int width, int height) {
  const double s = std::min(static_cast<double>(tile_w) / width, static_cast<double>(picture_h) / height);
  const int w = static_cast<int>(std::lround(width * s)), h = static_cast<int>(std::lround(height * s));
  return {(tile_w - w) / 2 + (pixel.x() + 0.5) * s, title_h + (picture_h - h) / 2 + (pixel.y() + 0.5) * s};
}

// Each ball's marker is a red ring centred on its pixel: the red pixels around the expected centre
// are many and centred on it.
void expect_balls_drawn(const cv::Mat& panel, const Detections& d, int width, int height) {
  const double s = std::min(static_cast<double>(tile_w) / width, static_cast<double>(picture_h) / height);
  for (const auto& b : d.balls) {
    const cv::Point2d c = on_colour_tile(b.pixel, width, height);
    const int r = static_cast<int>(std::sqrt(static_cast<double>(b.pixels) / CV_PI) * s) + 16;
    double n = 0, sx = 0, sy = 0;
    for (int y = static_cast<int>(c.y) - r; y <= static_cast<int>(c.y) + r; ++y)
      for (int x = static_cast<int>(c.x) - r; x <= static_cast<int>(c.x) + r; ++x)
        if (x >= 0 && y >= title_h && x < tile_w && y < title_h + picture_h && panel.at<cv::Vec3b>(y, x) == ball_ink)
          n += 1, sx += x, sy += y;
    ASSERT_GT(n, 20) << "no ball marker near (" << c.x << ", " << c.y << ")";
    EXPECT_NEAR(sx / n, c.x, 3.0);
    EXPECT_NEAR(sy / n, c.y, 3.0);
  }
}

TEST_P(PerceptionTest, DebugPanelMarksBallsRobotAndLegendsBesideThePictures) {
  const Rendered& r = default_frame();
  parvis::Perception perception(ex(), r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth);
  perception.set_field_pose(r.frame.field_from_robot);
  const Detections d = perception.process(parvis::host_view(r.frame.depth), parvis::host_view(r.frame.colour));
  ASSERT_EQ(d.balls.size(), 2u);
  const cv::Mat panel = parvis::debug_panel(perception, d);
  expect_debug_layout(panel);
  expect_balls_drawn(panel, d, r.model.depth_width(), r.model.depth_height());
  // Without detections the colour tile has no marker colour at all: the markers above are the balls'.
  const cv::Mat bare = parvis::debug_panel(perception, Detections{});
  EXPECT_EQ(count(bare, cv::Rect(0, title_h, tile_w, picture_h), ball_ink), 0);
  // The LUT tile's legend strip shows the scene table's classes (ball, field, line: bits 0, 1, 2).
  const cv::Rect lut_footer(tile_w, title_h + picture_h, tile_w, footer_h);
  for (const cv::Vec3b& c : {cv::Vec3b(0, 140, 255), cv::Vec3b(0, 170, 0), cv::Vec3b(255, 255, 255)})
    EXPECT_GT(count(panel, lut_footer, c), 50) << c;
  // The height-band tile's legend strip shows the three band colours; every map tile the robot.
  const cv::Rect band_footer(0, tile_h + title_h + picture_h, tile_w, footer_h);
  for (const cv::Vec3b& c : {cv::Vec3b(0, 200, 0), cv::Vec3b(255, 80, 0), cv::Vec3b(0, 230, 255)})
    EXPECT_GT(count(panel, band_footer, c), 50) << c;
  for (int t = 4; t < 7; ++t) {
    const cv::Rect picture(tile_rect(t).x, tile_rect(t).y + title_h, tile_w, picture_h);
    EXPECT_GT(count(panel, picture, robot_marker), 30) << "tile " << t;
    EXPECT_EQ(count(panel, cv::Rect(picture.x, picture.y - title_h, tile_w, title_h), robot_marker), 0);
  }
}

TEST_P(PerceptionTest, DebugPanelOfAnOddDepthSizeKeepsItsLayout) {
  parvis::sim::Rig rig = parvis::sim::Rig::generic();
  rig.depth.width = 333;
  rig.depth.height = 251;
  rig.depth.cx = 166.0f;
  rig.depth.cy = 125.0f;
  rig.depth.fx = rig.depth.fy = 240.0f;
  const parvis::sim::Renderer renderer(rig);
  const Rendered r{renderer.render(parvis::sim::default_scene(), 0), parvis::sim::camera_model(renderer.rig())};
  ASSERT_EQ(r.model.depth_width(), 333);
  parvis::Perception perception(ex(), r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth);
  const Detections d = perception.process(parvis::host_view(r.frame.depth), parvis::host_view(r.frame.colour));
  EXPECT_FALSE(d.balls.empty());
  cv::Mat panel;
  ASSERT_NO_THROW(panel = parvis::debug_panel(perception, d));
  expect_debug_layout(panel);
  expect_balls_drawn(panel, d, 333, 251);
}

PARVIS_INSTANTIATE_BACKENDS(PerceptionTest);

TEST(PerceptionAcrossBackends, SameDetections) {
  std::vector<Detections> all;
  for (const auto& backend : parvis_test::test_backends())
    all.push_back(detect(parvis_test::executor_for(backend), default_frame()));
  for (const auto& d : all) {
    ASSERT_EQ(d.balls.size(), all[0].balls.size());
    ASSERT_EQ(d.obstacles.size(), all[0].obstacles.size());
    for (std::size_t i = 0; i < d.balls.size(); ++i) {
      EXPECT_EQ(d.balls[i].pixels, all[0].balls[i].pixels);
      EXPECT_LT((d.balls[i].robot - all[0].balls[i].robot).norm(), 1.0f);
    }
    for (std::size_t i = 0; i < d.obstacles.size(); ++i) {
      EXPECT_EQ(d.obstacles[i].cells, all[0].obstacles[i].cells);
      EXPECT_EQ(d.obstacles[i].points, all[0].obstacles[i].points);
    }
  }
}

std::string config_error(const std::string& yaml) {
  try {
    PerceptionConfig::parse(yaml, "test.yaml");
  } catch (const parvis::Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PerceptionConfigFile, ReadsEveryKnownKey) {
  const PerceptionConfig c = PerceptionConfig::parse(
      "%YAML:1.0\n---\nprofile: false\nball_obstacle_radius_mm: 0\n"
      "registration:\n  min_depth_mm: 600\n  max_depth_mm: 6000\n  occlusion_filter: false\n  colour_format: rgb8\n"
      "ball:\n  classes: [ball, orange]\n  morphology: [erode, erode, dilate]\n  morphology_threshold: 4\n"
      "  connectivity: 4\n  min_pixels: 9\n  diameter_mm: 200\n  min_area_ratio: 0.5\n  max_area_ratio: 2\n"
      "obstacles:\n  cell_mm: 40\n  rows: 100\n  cols: 120\n  band_edges_mm: [20, 200, 700, 2000]\n"
      "  thresholds: [10, 20, 30]\n  sigma_lateral: 1.5\n  threshold: 0.2\n  min_cells: 2\n");
  EXPECT_FALSE(c.profile);
  EXPECT_EQ(c.ball_obstacle_radius_mm, 0.0f);
  EXPECT_EQ(c.registration.min_depth_mm, 600.0f);
  EXPECT_FALSE(c.registration.occlusion_filter);
  EXPECT_EQ(c.registration.colour_format, parvis::PixelFormat::rgb8);
  EXPECT_EQ(c.ball_classes, (std::vector<std::string>{"ball", "orange"}));
  ASSERT_EQ(c.ball.morphology.size(), 3u);
  EXPECT_EQ(c.ball.morphology[1].op, parvis::MorphOp::erode);
  EXPECT_EQ(c.ball.morphology[2].threshold, 4);
  EXPECT_EQ(c.ball.connectivity, parvis::Connectivity::four);
  EXPECT_EQ(c.obstacles.grid.cell, 40.0f);
  EXPECT_EQ(c.obstacles.grid.cols, 120);
  EXPECT_EQ(c.obstacles.grid.band_edges[3], 2000.0f);
  EXPECT_EQ(c.obstacles.object_points.thresholds[2], 30.0f);
  EXPECT_EQ(c.obstacles.threshold, 0.2f);
}

TEST(PerceptionConfigFile, BadKeysAndValuesNameTheKey) {
  EXPECT_NE(config_error("%YAML:1.0\n---\nbal:\n  min_pixels: 3\n").find("key 'bal'"), std::string::npos);
  EXPECT_NE(config_error("%YAML:1.0\n---\nball:\n  min_pixel: 3\n").find("key 'min_pixel'"), std::string::npos);
  EXPECT_NE(config_error("%YAML:1.0\n---\nball:\n  min_pixels: 0\n").find("ball: min_pixels is 0, outside"),
            std::string::npos)
      << config_error("%YAML:1.0\n---\nball:\n  min_pixels: 0\n");
  EXPECT_NE(config_error("%YAML:1.0\n---\nball:\n  diameter_mm: big\n").find("diameter_mm must be a number"),
            std::string::npos);
  EXPECT_NE(config_error("%YAML:1.0\n---\nball:\n  morphology: [erode, open]\n").find("'open'"), std::string::npos);
  EXPECT_NE(config_error("%YAML:1.0\n---\nobstacles:\n  band_edges_mm: [1, 2]\n").find("band_edges_mm"),
            std::string::npos);
  EXPECT_NE(config_error("%YAML:1.0\n---\nobstacles:\n  band_edges_mm: [5, 4, 3, 2]\n").find("band_edges"),
            std::string::npos);
  EXPECT_NE(
      config_error("%YAML:1.0\n---\nregistration:\n  min_depth_mm: 900\n  max_depth_mm: 800\n").find("min_depth_mm"),
      std::string::npos);
  EXPECT_NE(config_error("%YAML:1.0\n---\nprofile: maybe\n").find("profile"), std::string::npos);
  EXPECT_NE(config_error("{ this is not: [valid").find("test.yaml"), std::string::npos);
  EXPECT_THROW(PerceptionConfig::load("/nonexistent/pipeline.yaml"), parvis::Error);
}

TEST(PerceptionConfigFile, ValuesThePipelinesWouldRefuseAreRefusedOnLoadNamingTheFile) {
  const std::string head = "%YAML:1.0\n---\nobstacles:\n  ";
  for (const char* thresholds : {"[.inf, 80, 80]", "[80, 1e39, 80]", "[80, 80, -.inf]", "[.nan, 80, 80]"}) {
    const std::string e = config_error(head + "thresholds: " + thresholds + "\n");
    EXPECT_NE(e.find("test.yaml.obstacles: thresholds"), std::string::npos) << thresholds << ": " << e;
  }
  // Grid errors name the file like every other error.
  for (const char* grid : {"band_edges_mm: [5, 4, 3, 2]", "x_max_mm: .nan", "cell_mm: .inf"}) {
    const std::string e = config_error(head + grid + "\n");
    EXPECT_NE(e.find("test.yaml"), std::string::npos) << grid << ": " << e;
  }
  EXPECT_NE(config_error("%YAML:1.0\n---\nball:\n  diameter_mm: .inf\n").find("test.yaml.ball: diameter_mm"),
            std::string::npos);
  EXPECT_NE(config_error("%YAML:1.0\n---\nregistration:\n  max_depth_mm: .nan\n").find("test.yaml.registration"),
            std::string::npos);
}

TEST_P(PerceptionTest, AnEmptyMorphologySequenceMeansNoMorphology) {
  const PerceptionConfig config = PerceptionConfig::parse("%YAML:1.0\n---\nball:\n  morphology: []\n", "test.yaml");
  EXPECT_TRUE(config.ball.morphology.empty());
  const Detections d = detect(ex(), default_frame(), config);
  EXPECT_EQ(d.balls.size(), 2u);  // the simulated balls need no cleaning
}

TEST_P(PerceptionTest, PosesThatAreNotRigidAreRefusedEverywhere) {
  const Rendered& r = default_frame();
  std::vector<Eigen::Isometry3f> bad;
  Eigen::Isometry3f pose = r.frame.robot_from_depth;
  pose.matrix()(1, 2) = std::nanf("");
  bad.push_back(pose);
  pose = r.frame.robot_from_depth;
  pose.linear() *= 3.0f;  // scaled: the ball would come out at three times its distance
  bad.push_back(pose);
  pose = r.frame.robot_from_depth;
  pose.linear().col(0) *= -1.0f;  // mirrored
  bad.push_back(pose);
  parvis::BallDetector balls(ex(), r.model.depth_width(), r.model.depth_height(), r.model.depth_camera().fx);
  parvis::ObstacleDetector obstacles(ex());
  const parvis::Image mask = ex().allocate(r.model.depth_width(), r.model.depth_height(), parvis::PixelFormat::u8);
  const parvis::Image cloud =
      ex().allocate(r.model.depth_width(), r.model.depth_height(), parvis::PixelFormat::xyz_f32);
  parvis::Perception perception(ex(), r.model, parvis_examples::scene_lut(), r.frame.robot_from_depth);
  for (const auto& p : bad) {
    EXPECT_NE(
        parvis_test::error_of([&] { balls.detect(mask, cloud, p); }).find("BallDetector::detect: robot_from_camera"),
        std::string::npos);
    EXPECT_NE(
        parvis_test::error_of([&] { obstacles.detect(cloud, p); }).find("ObstacleDetector::detect: robot_from_camera"),
        std::string::npos);
    EXPECT_NE(parvis_test::error_of([&] { perception.set_pose(p); }).find("Perception::set_pose"), std::string::npos);
    EXPECT_NE(parvis_test::error_of([&] { perception.set_field_pose(p); }).find("Perception::set_field_pose"),
              std::string::npos);
    EXPECT_THROW(parvis::Perception(ex(), r.model, parvis_examples::scene_lut(), p), parvis::Error);
  }
  // The pipeline still gives the right frame afterwards.
  EXPECT_EQ(perception.process(parvis::host_view(r.frame.depth), parvis::host_view(r.frame.colour)).balls.size(), 2u);
}

}  // namespace
