// The colour-camera pipeline end to end: a drawn field scene with a known ball, robot and
// boundary; identical results on every backend, on drawn and on real MSL frames; field colour
// adaptation; the config's YAML; bad input.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "backends.hpp"
#include "errors.hpp"
#include "eval/colour_lut.hpp"
#include "parvis/colour_debug_view.hpp"
#include "parvis/colour_detector.hpp"
#include "parvis/opencv.hpp"
#include "test_images.hpp"

namespace {

using parvis::ColourDetector;
using parvis::ColourDetectorConfig;

// A field seen from a robot: the hall above row `horizon`, green carpet below with a white line, a
// black robot standing on the far edge of the field and an orange ball on the carpet.
struct Scene {
  cv::Mat bgr;
  int horizon;
  cv::Point ball;
  int ball_radius;
  cv::Rect robot;
};

Scene drawn_scene(int width, int height, unsigned seed, cv::Scalar grass = {40, 150, 50}) {
  Scene s;
  s.horizon = height / 3;
  s.bgr = cv::Mat(height, width, CV_8UC3, cv::Scalar(150, 130, 120));  // hall walls: grey-blue
  cv::rectangle(s.bgr, {0, s.horizon, width, height - s.horizon}, grass, cv::FILLED);
  cv::line(s.bgr, {0, s.horizon + height / 4}, {width, s.horizon + height / 5}, cv::Scalar(255, 255, 255),
           std::max(2, height / 100));
  s.robot = {width / 5, s.horizon - height / 10, width / 8, height / 6};
  cv::rectangle(s.bgr, s.robot, cv::Scalar(20, 20, 20), cv::FILLED);
  s.ball = {width * 3 / 5, s.horizon + height / 3};
  s.ball_radius = std::max(4, height / 30);
  cv::circle(s.bgr, s.ball, s.ball_radius, cv::Scalar(0, 140, 255), cv::FILLED);
  // Sensor noise, so that nothing is exactly uniform.
  cv::Mat noise(s.bgr.size(), CV_8UC3);
  cv::theRNG().state = seed;
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(4));
  cv::add(s.bgr, noise, s.bgr, cv::noArray(), CV_8UC3);
  return s;
}

// The share of a candidate's box that lies inside `r`.
double inside_share(const parvis::PixelBox& b, const cv::Rect& r) {
  const cv::Rect box(b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
  return box.area() > 0 ? static_cast<double>((box & r).area()) / box.area() : 0.0;
}

class ColourDetectorTest : public parvis_test::BackendTest {};

TEST_P(ColourDetectorTest, FindsTheDrawnBallRobotAndBoundary) {
  for (auto [w, h] : {std::pair{320, 240}, std::pair{608, 800}}) {
    const Scene s = drawn_scene(w, h, 3);
    ColourDetector detector(ex(), w, h, parvis_examples::default_colour_lut());
    const auto& d = detector.detect(parvis::host_view(s.bgr));
    ASSERT_GE(d.accepted_balls, 1) << w << "x" << h;
    const auto& best = d.balls.front();
    EXPECT_TRUE(best.accepted);
    EXPECT_NEAR(best.x + 0.5f, s.ball.x, 1.5f);
    EXPECT_NEAR(best.y + 0.5f, s.ball.y, 1.5f);
    EXPECT_EQ(d.accepted_balls, 1) << "one ball drawn";
    for (std::size_t i = 1; i < d.balls.size(); ++i) EXPECT_LE(d.balls[i].score, d.balls[i - 1].score);
    // The boundary follows the carpet's edge except where the robot stands on it; the hull bridges the robot.
    const auto& b = detector.boundary();
    ASSERT_EQ(b.hull.size(), static_cast<std::size_t>(w));
    for (int x = 0; x < w; ++x) EXPECT_NEAR(b.hull[x], s.horizon, 2) << "column " << x;
    bool found_robot = false;
    for (const auto& o : d.obstacles)
      if (o.candidate.accepted && (inside_share(o.candidate.box, s.robot) > 0.5)) found_robot = true;
    EXPECT_TRUE(found_robot) << w << "x" << h;
    EXPECT_FALSE(d.stages.empty());
    EXPECT_EQ(detector.ball_features().size(), d.balls.size() * parvis::colour_ball_feature_names().size());
  }
}

int count_colour(const cv::Mat& picture, const cv::Rect& area, const cv::Vec3b& colour) {
  const cv::Rect r = area & cv::Rect(0, 0, picture.cols, picture.rows);
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) n += picture.at<cv::Vec3b>(y, x) == colour;
  return n;
}

// colour_debug_view.hpp's layout: 2w x (h + 84k), a 24k-row title strip above the tiles and a
// 60k-row legend strip below, k = max(1, w / 640); accepted balls in green (BGR 0, 255, 0).
TEST_P(ColourDetectorTest, DebugPictureHasBothTilesTitlesAndLegendsBesideThem) {
  const cv::Vec3b strip(48, 48, 48), title_ink(255, 255, 255), accepted(0, 255, 0);
  for (auto [w, h] : {std::pair{320, 240}, std::pair{640, 480}, std::pair{608, 800}, std::pair{1280, 720}}) {
    const Scene s = drawn_scene(w, h, 5);
    ColourDetector detector(ex(), w, h, parvis_examples::default_colour_lut());
    const auto& d = detector.detect(parvis::host_view(s.bgr));
    ASSERT_EQ(d.accepted_balls, 1) << w << "x" << h;
    cv::Mat picture;
    ASSERT_NO_THROW(picture = parvis::colour_debug_picture(s.bgr, detector, d));
    const int k = std::max(1, w / 640), title_h = 24 * k, legend_h = 60 * k;
    ASSERT_EQ(picture.cols, 2 * w) << w << "x" << h;
    ASSERT_EQ(picture.rows, h + title_h + legend_h) << w << "x" << h;
    // The title strip holds its background and its ink only, and the frame starts below it.
    const cv::Rect title(0, 0, 2 * w, title_h);
    const int ink = count_colour(picture, title, title_ink);
    EXPECT_EQ(count_colour(picture, title, strip) + ink, title.area()) << w << "x" << h;
    EXPECT_GT(ink, 100);
    EXPECT_EQ(picture.at<cv::Vec3b>(title_h + h - 1, w - 1), s.bgr.at<cv::Vec3b>(h - 1, w - 1));
    // The accepted ball's box is drawn around the drawn ball, on the left tile.
    const int r = s.ball_radius + 6 * k;
    const cv::Rect around(s.ball.x - r, title_h + s.ball.y - r, 2 * r, 2 * r);
    EXPECT_GT(count_colour(picture, around, accepted), 4 * s.ball_radius) << w << "x" << h;
    parvis::ColourDetections rejected = d;
    for (auto& b : rejected.balls) b.accepted = false;
    rejected.accepted_balls = 0;
    EXPECT_EQ(count_colour(parvis::colour_debug_picture(s.bgr, detector, rejected), around, accepted), 0);
    // A ground point adds its distance to the accepted ball's label: more green text on the tile.
    parvis::ColourDetections with_ground = d, without_ground = d;
    for (auto& c : with_ground.balls) c.ground = {2000.0f, -500.0f};
    for (auto& c : without_ground.balls) c.ground = Eigen::Vector2f::Constant(std::nanf(""));
    const cv::Rect left_tile(0, title_h, w, h);
    EXPECT_GT(count_colour(parvis::colour_debug_picture(s.bgr, detector, with_ground), left_tile, accepted),
              count_colour(parvis::colour_debug_picture(s.bgr, detector, without_ground), left_tile, accepted) + 20);
    // Legends: the detection colours below the frame, the class colours below the segmentation.
    const cv::Rect left_legend(0, title_h + h, w, legend_h), right_legend(w, title_h + h, w, legend_h);
    for (const cv::Vec3b& c : {cv::Vec3b(255, 255, 0), cv::Vec3b(0, 255, 255), accepted, cv::Vec3b(0, 0, 255)})
      EXPECT_GT(count_colour(picture, left_legend, c), 50) << w << "x" << h << " " << c;
    for (const cv::Vec3b& c : {cv::Vec3b(0, 140, 255), cv::Vec3b(40, 160, 40), cv::Vec3b(200, 60, 20)})
      EXPECT_GT(count_colour(picture, right_legend, c), 50) << w << "x" << h << " " << c;
  }
  ColourDetector detector(ex(), 320, 240, parvis_examples::default_colour_lut());
  const Scene s = drawn_scene(320, 240, 5);
  const auto& d = detector.detect(parvis::host_view(s.bgr));
  EXPECT_ERROR_WITH(parvis::colour_debug_picture(cv::Mat(10, 10, CV_8UC3), detector, d), "colour_debug_picture: frame");
}

TEST_P(ColourDetectorTest, FieldColourAdaptsBelowTheBoundaryOnly) {
  // Below a strip of known grass, the left half of the carpet is a grey-green the table lacks and
  // the right half another one that the hall shows too (top right corner): only the first may join
  // the field class. It joins from its rim inwards, frame by frame, as Bit-Bots' dynamic colour does.
  Scene s = drawn_scene(320, 240, 7);
  const cv::Scalar other_green(110, 140, 115), hall_green(100, 125, 110);
  const int strip = 30;
  cv::rectangle(s.bgr, {0, s.horizon + strip, 160, 240 - s.horizon - strip}, other_green, cv::FILLED);
  cv::rectangle(s.bgr, {160, s.horizon + strip, 160, 240 - s.horizon - strip}, hall_green, cv::FILLED);
  cv::rectangle(s.bgr, {280, 0, 40, 20}, hall_green, cv::FILLED);
  const parvis::Lut lut = parvis_examples::default_colour_lut();
  const auto cell_of = [&](const cv::Scalar& c) {
    return lut.index(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2]));
  };
  const std::uint8_t field = static_cast<std::uint8_t>(1u << lut.class_index("field"));
  ASSERT_FALSE(lut.data()[cell_of(other_green)] & field);
  ASSERT_FALSE(lut.data()[cell_of(hall_green)] & field);
  ColourDetectorConfig config;
  config.adaptation.enabled = true;
  config.adaptation.min_count = 10;
  config.adaptation.surround_threshold = 3;  // the patch's rim row has the strip's 3 field pixels above it
  ColourDetector detector(ex(), 320, 240, lut, {}, config);
  for (int frame = 0; frame < 4; ++frame) detector.detect(parvis::host_view(s.bgr));
  EXPECT_TRUE(detector.lut().data()[cell_of(other_green)] & field) << "a colour only below the boundary joins";
  EXPECT_FALSE(detector.lut().data()[cell_of(hall_green)] & field) << "a colour seen above it never does";
  // The table's own field cells stay whatever the frames show.
  for (std::uint32_t c = 0; c < lut.cells(); ++c) {
    if (lut.data()[c] & field) {
      ASSERT_TRUE(detector.lut().data()[c] & field) << "cell " << c;
    }
  }
  // Without adaptation the table never changes.
  ColourDetector fixed(ex(), 320, 240, lut);
  fixed.detect(parvis::host_view(s.bgr));
  EXPECT_TRUE(fixed.lut() == lut);
}

TEST_P(ColourDetectorTest, BadInputIsRefusedNamingTheArgument) {
  const parvis::Lut lut = parvis_examples::default_colour_lut();
  EXPECT_ERROR_WITH(ColourDetector(ex(), 320, 1, lut), "ColourDetector: height is 1");
  EXPECT_ERROR_WITH(ColourDetector(ex(), 0, 240, lut), "ColourDetector: width is 0");
  EXPECT_ERROR_WITH(ColourDetector(ex(), 5000, 240, lut), "ColourDetector: width is 5000");
  parvis::Lut no_field(parvis::ChannelOrder::bgr);
  no_field.add_class("ball");
  EXPECT_ERROR_WITH(ColourDetector(ex(), 320, 240, no_field), "ColourDetector: lut has no field class 'field'");
  parvis::Lut no_ball(parvis::ChannelOrder::bgr);
  no_ball.add_class("field");
  EXPECT_ERROR_WITH(ColourDetector(ex(), 320, 240, no_ball), "ColourDetector: lut has no ball class 'ball'");
  ColourDetectorConfig bad;
  bad.ball.threshold = 2;
  EXPECT_ERROR_WITH(ColourDetector(ex(), 320, 240, lut, {}, bad), "ColourDetector: config.ball.threshold is 2");
  bad = {};
  bad.boundary.column_step = 0;
  EXPECT_ERROR_WITH(ColourDetector(ex(), 320, 240, lut, {}, bad), "config.boundary.column_step is 0");
  ColourDetector detector(ex(), 320, 240, lut);
  const cv::Mat small(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_ERROR_WITH(detector.detect(parvis::host_view(small)), "ColourDetector::detect: colour is 100x100");
  const parvis::Image rgb = ex().allocate(320, 240, parvis::PixelFormat::rgb8);
  EXPECT_ERROR_WITH(detector.detect(rgb), "ColourDetector::detect: colour must be bgr8 or bgrx8");
  EXPECT_ERROR_WITH(detector.detect(parvis::Image()), "ColourDetector::detect: colour is 0x0");
}

PARVIS_INSTANTIATE_BACKENDS(ColourDetectorTest);

// Everything the detector reports, to compare backends exactly.
struct Snapshot {
  std::vector<int> boundary;
  std::vector<float> ball_features, obstacle_features;
  std::vector<std::tuple<float, float, int, int, int, int, std::int64_t, float, bool>> candidates;
};

Snapshot snapshot(const parvis::Executor& ex, const cv::Mat& frame, const parvis::Lut& lut) {
  ColourDetector detector(ex, frame.cols, frame.rows, lut);
  const auto& d = detector.detect(parvis::host_view(frame));
  Snapshot s;
  s.boundary = detector.boundary().points;
  s.boundary.insert(s.boundary.end(), detector.boundary().hull.begin(), detector.boundary().hull.end());
  s.ball_features = detector.ball_features();
  s.obstacle_features = detector.obstacle_features();
  auto add = [&](const parvis::ColourCandidate& c) {
    s.candidates.emplace_back(c.x, c.y, c.box.x0, c.box.y0, c.box.x1, c.box.y1, c.pixels, c.score, c.accepted);
  };
  for (const auto& c : d.balls) add(c);
  for (const auto& o : d.obstacles) add(o.candidate);
  return s;
}

void expect_same(const Snapshot& a, const Snapshot& b, const std::string& what) {
  EXPECT_EQ(a.boundary, b.boundary) << what;
  ASSERT_EQ(a.ball_features.size(), b.ball_features.size()) << what;
  for (std::size_t i = 0; i < a.ball_features.size(); ++i) {  // NaN features compare equal here
    if (!(std::isnan(a.ball_features[i]) && std::isnan(b.ball_features[i]))) {
      ASSERT_EQ(a.ball_features[i], b.ball_features[i]) << what << " feature " << i;
    }
  }
  ASSERT_EQ(a.obstacle_features.size(), b.obstacle_features.size()) << what;
  for (std::size_t i = 0; i < a.obstacle_features.size(); ++i) {
    if (!(std::isnan(a.obstacle_features[i]) && std::isnan(b.obstacle_features[i]))) {
      ASSERT_EQ(a.obstacle_features[i], b.obstacle_features[i]) << what << " obstacle feature " << i;
    }
  }
  EXPECT_EQ(a.candidates, b.candidates) << what;
}

TEST(ColourDetectorBackends, IdenticalOnEveryBackendAndThreadCount) {
  std::vector<parvis::Executor> executors{parvis::Executor::cpu(1), parvis::Executor::cpu(2)};
  for (const auto& name : parvis_test::test_backends()) executors.push_back(parvis_test::executor_for(name));
  const parvis::Lut lut = parvis_examples::default_colour_lut();
  std::vector<cv::Mat> frames{drawn_scene(608, 800, 11).bgr, drawn_scene(333, 211, 12).bgr};
#ifdef PARVIS_DATA_DIR
  for (const char* name : {"images/20190606/r2/cam0_20190606_204236.jpg", "images/20220715/r7/cam0_20220715_171102.jpg",
                           "images/20240716/r5/cam0_20240716_115636.jpg"}) {
    const cv::Mat real = cv::imread(parvis_test::data_path(std::string("msl_train/") + name), cv::IMREAD_COLOR);
    ASSERT_FALSE(real.empty()) << name;
    frames.push_back(real);
  }
#endif
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Snapshot first = snapshot(executors.front(), frames[f], lut);
    EXPECT_FALSE(first.candidates.empty()) << "frame " << f;
    for (std::size_t e = 1; e < executors.size(); ++e)
      expect_same(first, snapshot(executors[e], frames[f], lut),
                  executors[e].description() + " frame " + std::to_string(f));
  }
}

TEST(ColourDetectorConfig, YamlRoundTripAndNamedErrors) {
  ColourDetectorConfig c;
  c.ball.threshold = 0.37f;
  c.obstacles.component_dilations = {2};
  c.adaptation.enabled = true;
  c.classes.ball_purity = {"a", "b"};
  // A small learned model, stored line by line.
  std::vector<float> x;
  std::vector<std::uint8_t> y;
  std::mt19937 rng(1);
  const int columns = static_cast<int>(parvis::colour_ball_feature_names().size());
  for (int i = 0; i < 200; ++i) {
    for (int k = 0; k < columns; ++k) x.push_back(static_cast<float>(rng() % 100));
    y.push_back(x[x.size() - columns] > 50 ? 1 : 0);
  }
  parvis::BoostedTreesOptions options;
  options.trees = 5;
  c.ball.model = parvis::BoostedTrees::train(x, columns, y, options);
  const std::string text = c.to_yaml();
  const ColourDetectorConfig back = ColourDetectorConfig::parse(text);
  EXPECT_EQ(back.to_yaml(), text);
  EXPECT_FLOAT_EQ(back.ball.threshold, 0.37f);
  ASSERT_FALSE(back.ball.model.empty());
  EXPECT_EQ(back.ball.model.probability(x.data()), c.ball.model.probability(x.data()));
  EXPECT_ERROR_WITH(ColourDetectorConfig::parse("%YAML:1.0\nball:\n  threshold: 3\n"), "config.ball: threshold is 3");
  EXPECT_ERROR_WITH(ColourDetectorConfig::parse("%YAML:1.0\nball:\n  colour: 3\n"),
                    "key 'colour' is not a known setting");
  EXPECT_ERROR_WITH(ColourDetectorConfig::parse("%YAML:1.0\nboundary:\n  search: sideways\n"),
                    "must be bottom_up or top_down");
  EXPECT_ERROR_WITH(ColourDetectorConfig::parse("%YAML:1.0\nball:\n  model: [ \"not a model\" ]\n"),
                    "config.ball.model");
  EXPECT_ERROR_WITH(ColourDetectorConfig::parse("%YAML:1.0\nobstacles:\n  component_dilations: [ 1.5 ]\n"),
                    "component_dilations");
  EXPECT_ERROR_WITH(ColourDetectorConfig::load("/nonexistent/colour.yaml"), "ColourDetectorConfig::load");
  ColourDetectorConfig wrong_model;
  wrong_model.obstacles.model = c.ball.model;  // trained on the ball features
  EXPECT_ERROR_WITH(wrong_model.validate("here"), "here: config.obstacles.model was trained on 33 features");
}

}  // namespace
