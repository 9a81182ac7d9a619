// detections.json (examples/demo/detections_json.hpp) against its published schema,
// docs/detections.schema.json: what the demo writes for the built-in scene and for a colour image
// conforms, and the check itself rejects a file that lacks a key or holds a wrong value.
#include <gtest/gtest.h>

#include <fstream>

#include "demo/detections_json.hpp"
#include "eval/colour_lut.hpp"
#include "eval/scene_lut.hpp"
#include "json_schema_check.hpp"
#include "parvis/opencv.hpp"
#include "parvis/perception.hpp"
#include "parvis/sim/renderer.hpp"

namespace {

parvis_test::JsonSchemaCheck schema() {
  std::ifstream in(std::string(PARVIS_SOURCE_DIR) + "/docs/detections.schema.json");
  EXPECT_TRUE(in.good());
  return parvis_test::JsonSchemaCheck(nlohmann::json::parse(in));
}

std::string joined(const std::vector<std::string>& problems) {
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  return all;
}

nlohmann::json scene_json(const parvis::Executor& ex) {
  const parvis::sim::Renderer renderer;
  const parvis::sim::Frame frame = renderer.render(parvis::sim::default_scene(), 0);
  parvis::PerceptionConfig config;
  config.registration.colour_format = parvis::PixelFormat::bgr8;
  parvis::Perception perception(ex, parvis::sim::camera_model(renderer.rig()), parvis_examples::scene_lut(),
                                frame.robot_from_depth, config);
  const parvis::Detections d = perception.process(parvis::host_view(frame.depth), parvis::host_view(frame.colour));
  EXPECT_GE(d.balls.size(), 2u);
  EXPECT_GE(d.obstacles.size(), 2u);
  const parvis_demo::FrameInfo info{"rgbd_scene",     "built-in",        frame.depth.cols,
                                    frame.depth.rows, frame.colour.cols, frame.colour.rows};
  return parvis_demo::to_json(ex, info, d);
}

TEST(DetectionsJson, TheBuiltInSceneConformsToTheSchema) {
  const parvis::Executor ex("cpu:2");
  const nlohmann::json j = scene_json(ex);
  EXPECT_EQ(joined(schema().problems(j)), "");
  EXPECT_EQ(j["schema_version"], parvis_demo::detections_schema_version);
  EXPECT_EQ(j["image_size"]["depth"], nlohmann::json::array({512, 424}));
  EXPECT_FALSE(j["timing"]["stages"].empty());
}

TEST(DetectionsJson, AColourImageConformsToTheSchema) {
  const parvis::Executor ex("cpu:2");
  const parvis::sim::Renderer renderer;
  const cv::Mat frame = renderer.render(parvis::sim::default_scene(), 0).colour;
  parvis::ColourDetector detector(ex, frame.cols, frame.rows, parvis_examples::default_colour_lut());
  const parvis::ColourDetections d = detector.detect(parvis::host_view(frame));
  const parvis_demo::FrameInfo info{"colour_image", "scene.png", 0, 0, frame.cols, frame.rows};
  const nlohmann::json j = parvis_demo::to_json(ex, info, d, detector.boundary());
  EXPECT_EQ(joined(schema().problems(j)), "");
  EXPECT_FALSE(j["image_size"].contains("depth"));
  EXPECT_TRUE(j.contains("boundary"));
}

// The check can fail: each broken copy of a conforming file is caught at the right place.
TEST(DetectionsJson, TheSchemaCheckRejectsBrokenFiles) {
  const parvis::Executor ex("cpu:2");
  const nlohmann::json good = scene_json(ex);
  const auto problems_of = [&](const std::function<void(nlohmann::json&)>& breakage) {
    nlohmann::json j = good;
    breakage(j);
    return joined(schema().problems(j));
  };
  EXPECT_NE(problems_of([](nlohmann::json& j) { j.erase("schema_version"); }).find("$: lacks schema_version"),
            std::string::npos);
  EXPECT_NE(problems_of([](nlohmann::json& j) { j["schema_version"] = 1; }).find("$.schema_version"),
            std::string::npos);
  EXPECT_NE(problems_of([](nlohmann::json& j) { j["balls"][0].erase("robot_mm"); }).find("$.balls[0]"),
            std::string::npos);
  EXPECT_NE(problems_of([](nlohmann::json& j) { j["obstacles"][0]["class"] = "tree"; }).find("$.obstacles[0]"),
            std::string::npos);
  EXPECT_NE(problems_of([](nlohmann::json& j) { j["image_size"]["depth"] = {512}; }).find("too few items"),
            std::string::npos);
  EXPECT_NE(problems_of([](nlohmann::json& j) { j["timing"]["total_ms"] = "fast"; }).find("not of type number"),
            std::string::npos);
}

}  // namespace
