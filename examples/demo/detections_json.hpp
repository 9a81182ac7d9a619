#pragma once
// detections.json as the demo writes it, in both modes. docs/detections.schema.json is its schema;
// `schema_version` changes whenever a key is renamed or removed, so that a team's parser can tell.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "parvis/colour_detector.hpp"
#include "parvis/detections.hpp"
#include "parvis/executor.hpp"
#include "parvis/version.hpp"

namespace parvis_demo {

inline constexpr int detections_schema_version = 2;

struct FrameInfo {
  std::string mode;  // "rgbd_scene", "rgbd_frame" or "colour_image"
  std::string inputs;
  int depth_width = 0, depth_height = 0, colour_width = 0, colour_height = 0;
};

inline nlohmann::json stages_json(const std::vector<parvis::StageTiming>& stages) {
  nlohmann::json rows = nlohmann::json::array();
  double total = 0;
  for (const auto& s : stages) {
    rows.push_back({{"stage", s.stage}, {"ms", s.milliseconds}});
    total += s.milliseconds;
  }
  return {{"stages", rows}, {"total_ms", total}};
}

inline nlohmann::json header_json(const parvis::Executor& ex, const FrameInfo& frame) {
  nlohmann::json size = {{"colour", {frame.colour_width, frame.colour_height}}};
  if (frame.depth_width > 0) size["depth"] = {frame.depth_width, frame.depth_height};
  return {{"schema", "parvis-detections"},
          {"schema_version", detections_schema_version},
          {"parvis_version", PARVIS_VERSION_STRING},
          {"backend", ex.backend_name()},
          {"backend_description", ex.description()},
          {"mode", frame.mode},
          {"inputs", frame.inputs},
          {"image_size", size}};
}

inline nlohmann::json to_json(const parvis::Executor& ex, const FrameInfo& frame, const parvis::Detections& d) {
  nlohmann::json out = header_json(ex, frame);
  out["balls"] = nlohmann::json::array();
  for (const auto& b : d.balls)
    out["balls"].push_back({{"pixel", {b.pixel.x(), b.pixel.y()}},
                            {"camera_mm", {b.camera.x(), b.camera.y(), b.camera.z()}},
                            {"robot_mm", {b.robot.x(), b.robot.y(), b.robot.z()}},
                            {"height_mm", b.height},
                            {"in_air", b.in_air},
                            {"above_camera", b.above_camera},
                            {"pixels", b.pixels},
                            {"points", b.points},
                            {"score", b.score}});
  out["obstacles"] = nlohmann::json::array();
  for (const auto& o : d.obstacles)
    out["obstacles"].push_back({{"position_mm", {o.position.x(), o.position.y()}},
                                {"extent_mm", {o.extent.x(), o.extent.y()}},
                                {"class", parvis::to_string(o.kind)},
                                {"cells", o.cells},
                                {"points", o.points}});
  out["timing"] = stages_json(d.stages);
  return out;
}

inline nlohmann::json to_json(const parvis::ColourCandidate& c) {
  nlohmann::json j{{"pixel", {c.x + 0.5f, c.y + 0.5f}},
                   {"box", {c.box.x0, c.box.y0, c.box.x1, c.box.y1}},
                   {"pixels", c.pixels},
                   {"score", c.score},
                   {"accepted", c.accepted},
                   {"merged", c.merged}};
  if (std::isfinite(c.ground.x())) j["ground_mm"] = {c.ground.x(), c.ground.y()};
  return j;
}

inline nlohmann::json to_json(const parvis::Executor& ex, const FrameInfo& frame, const parvis::ColourDetections& d,
                              const parvis::FieldBoundary& boundary) {
  nlohmann::json out = header_json(ex, frame);
  out["balls"] = nlohmann::json::array();
  for (const auto& b : d.balls) out["balls"].push_back(to_json(b));
  out["obstacles"] = nlohmann::json::array();
  for (const auto& o : d.obstacles) {
    auto j = to_json(o.candidate);
    j["kind"] = o.kind == parvis::ColourObstacleKind::boundary_dent ? "boundary_dent" : "dark_region";
    out["obstacles"].push_back(j);
  }
  out["boundary"] = {{"first_column", boundary.first_column},
                     {"column_step", boundary.column_step},
                     {"points", boundary.points},
                     {"hull", boundary.hull}};
  out["timing"] = stages_json(d.stages);
  return out;
}

}  // namespace parvis_demo
