#pragma once
// What the trackers (ball_tracker.hpp, obstacle_tracker.hpp) take in: where the robot stands, and
// measurements with their noise. Host code, millimetres and seconds like the rest of parvis.
//
// The trackers keep their state in a frame fixed to the ground: the field frame when the caller
// knows the robot's field pose, or the odometry frame (wherever odometry started) otherwise. Either
// way the caller gives, with every update, the robot's pose in that frame; measurements are in the
// robot frame (SPEC 0: x forward, y left, z up, origin on the ground under the robot), as the
// pipelines' detections are.

#include <optional>

#include <Eigen/Core>

namespace parvis {

struct BallDetection;
struct ObstacleDetection;
class ColourCamera;

// The robot's pose in the trackers' ground-fixed frame: position (mm) and heading (radians about z,
// counter-clockwise from the frame's x axis).
struct GroundPose {
  double x_mm = 0, y_mm = 0, heading = 0;

  // This pose moved by an odometry increment given in this pose's own robot frame (what wheel
  // odometry reports between two frames): the increment's (x_mm, y_mm) is turned by this heading.
  GroundPose then(const GroundPose& increment) const;
  // Robot frame -> ground frame, for points (z unchanged) and for vectors (rotation only).
  Eigen::Vector3d to_ground(const Eigen::Vector3d& robot_point) const;
  Eigen::Vector3d to_robot(const Eigen::Vector3d& ground_point) const;
  Eigen::Matrix3d rotation() const;  // ground <- robot
};

// A ball seen in one frame: its centre in the robot frame and the covariance of that position
// (mm^2, robot frame, symmetric positive definite).
struct BallMeasurement {
  Eigen::Vector3d position_mm{0, 0, 0};
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 100.0;
};

// An obstacle's ground position in the robot frame and its covariance (mm^2).
struct ObstacleMeasurement {
  Eigen::Vector2d position_mm{0, 0};
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 2500.0;
};

// How far an RGB-D ball centre is off, by the geometry of the sensor. Along the ray from the
// camera: sigma = axial_mm + axial_mm_per_m2 * (range / 1 m)^2 (a time-of-flight camera's depth
// error grows with the square of the range); across it: the pixel error seen at that range,
// lateral_px * range / focal_px, never below axial_mm. The defaults are about three times what
// BallDetector's centres scatter on the simulator's Kinect v2 frames (2-3 mm along the ray and 1.5-3
// mm across at 2-3 m, docs/pipelines/tracking.md): a real sensor is noisier than the simulated one.
struct RgbdNoiseModel {
  double axial_mm = 3;
  double axial_mm_per_m2 = 1;
  double lateral_px = 1.0;
  double focal_px = 366;  // Kinect v2 depth camera

  // Throws parvis::Error "<function>: <prefix><field> ..." for a negative, zero focal or non-finite value.
  void validate(const char* function, const char* prefix = "noise.") const;
};

// The covariance of a ball centre at `ball_robot` seen from a camera at `camera_robot` (both robot
// frame, mm): the model's axial variance along the ray, its lateral variance across it.
Eigen::Matrix3d rgbd_ball_covariance(const Eigen::Vector3d& ball_robot, const Eigen::Vector3d& camera_robot,
                                     const RgbdNoiseModel& noise = {});
// A BallDetector detection as a measurement. A ball partly hidden (by a robot, the image's edge)
// shows fewer pixels than a whole one and its visible centre is off the true one: the standard
// deviations grow by (expected_pixels / pixels)^2 (at most 100x) when it shows fewer.
BallMeasurement ball_measurement(const BallDetection& detection, const Eigen::Vector3d& camera_robot,
                                 const RgbdNoiseModel& noise = {});

// A ball the colour pipeline saw with the point where it touches the ground at image point (x, y):
// the ground point through the camera model, its covariance the pixel noise (pixel_sigma, pixels,
// in x and y) carried through the model's local Jacobian (so it grows with range as the model
// makes it), the centre ball_radius_mm above the ground with height_sigma_mm. Empty where the
// camera has no geometry or the point sees no ground (above the horizon, or so close to it that
// one pixel moves the point more than 10 m).
std::optional<BallMeasurement> colour_ball_measurement(const ColourCamera& camera, float x_px, float y_px,
                                                       double ball_radius_mm = 110, double pixel_sigma = 1.5,
                                                       double height_sigma_mm = 30);

// An obstacle's ground position: sigma = base_mm + per_m_mm * (distance / 1 m), the same in every
// direction (the obstacle detector's cells and the depth error both grow with range).
struct ObstacleNoiseModel {
  double base_mm = 60;
  double per_m_mm = 25;
  void validate(const char* function, const char* prefix = "noise.") const;
};
ObstacleMeasurement obstacle_measurement(const ObstacleDetection& detection, const ObstacleNoiseModel& noise = {});

namespace detail {
// The trackers' shared bookkeeping (src/tracking/track_table.hpp); here only because their classes
// hold vectors of it.
struct GatedPair {
  double cost;  // squared Mahalanobis distance
  int track, measurement;
};
struct TrackRules {
  int confirm_hits;
  int tentative_misses;
  double max_unseen_s;
};
}  // namespace detail

}  // namespace parvis
