#pragma once
// What the detection pipelines report (SPEC 9). Robot frame: x forward, y left, z up, mm, origin
// on the ground under the robot; camera frame: optical (X right, Y down, Z forward), mm.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "parvis/executor.hpp"

namespace parvis {

struct BallDetection {
  std::int32_t label = 0;           // the component's canonical label in the labelled mask
  Eigen::Vector2d pixel{0, 0};      // centroid in the depth image, pixels
  std::int64_t pixels = 0;          // mask pixels of the component
  std::int64_t points = 0;          // of them, pixels with a valid 3-D point
  Eigen::Vector3f camera{0, 0, 0};  // sphere centre, camera frame, corrected for the visible surface
  Eigen::Vector3f robot{0, 0, 0};   // the same in the robot frame
  float height = 0;                 // robot-frame z of the centre
  bool in_air = false;              // its lowest point is above the ground by more than the margin
  bool above_camera = false;        // its centre is higher than the camera
  float expected_pixels = 0;        // what a ball of the configured diameter covers at that range
  float score = 0;                  // 1 = exactly the expected area, falling to 0 away from it
};

enum class ObstacleKind : std::uint8_t { robot = 2, tall_obstacle = 3 };
const char* to_string(ObstacleKind kind);

struct ObstacleDetection {
  std::int32_t label = 0;
  Eigen::Vector2f position{0, 0};  // ground position (x, y), robot frame, mm
  Eigen::Vector2f extent{0, 0};    // size of its cells' bounding box along x and y, mm
  ObstacleKind kind = ObstacleKind::robot;
  std::int64_t cells = 0;   // cells of the thresholded map
  std::int64_t points = 0;  // supporting points (all bands) in those cells
};

struct Detections {
  std::vector<BallDetection> balls;
  std::vector<ObstacleDetection> obstacles;
  // One row per launch of the frame, in order (the rows of the paper's Table II), when profiling.
  std::vector<StageTiming> stages;
};

}  // namespace parvis
