#pragma once
// Both detection pipelines on one executor over one frame (SPEC 9): registration with the LUT
// fused in computes the point cloud once; the ball pipeline reads its class mask and cloud, the
// obstacle pipeline the same cloud. Intermediate data stays on the device; only detections (and,
// on request, debug pictures) come back.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "parvis/ball_detector.hpp"
#include "parvis/camera_model.hpp"
#include "parvis/lut_segment.hpp"
#include "parvis/obstacle_detector.hpp"
#include "parvis/registration.hpp"

namespace parvis {

struct PerceptionConfig {
  // The pipelines look as far as the paper's experiments (7.4 m), beyond SPEC 1's 4.5 m default.
  RegistrationOptions registration{500.0f, 8000.0f, true, false, PixelFormat::bgr8};
  std::vector<std::string> ball_classes{"ball"};  // LUT class names that are ball colour
  BallDetectorConfig ball;                        // its class_bits are set from ball_classes
  ObstacleDetectorConfig obstacles;
  bool profile = true;  // per-stage timings in every Detections
  // A ball in the air fills the mid band of a few cells, which SPEC 7 calls a robot: obstacles
  // within this ground distance of a detected ball are dropped (0 keeps them).
  float ball_obstacle_radius_mm = 300.0f;
  // With a field pose (set_field_pose), obstacles outside the field's outline plus this margin are
  // dropped: desks, walls and the audience (the paper excludes them the same way).
  float field_length_mm = 18000.0f, field_width_mm = 12000.0f, field_margin_mm = 1000.0f;

  // YAML (or JSON) through cv::FileStorage with the sections registration, ball, obstacles and the
  // key profile; every key optional, unknown keys and out-of-range values are errors naming them.
  // A YAML text starts with %YAML:1.0 and holds one block mapping: other shapes, on some of which
  // OpenCV 4.6 never returns, are refused naming the line (docs/robustness.md). docs/pipelines/pipelines.md
  // lists the keys.
  static PerceptionConfig parse(const std::string& text, const std::string& source = "config");
  static PerceptionConfig load(const std::string& path);
};

class Perception {
 public:
  Perception(const Executor& executor, const CameraModel& model, const Lut& lut,
             const Eigen::Isometry3f& robot_from_camera, PerceptionConfig config = {});

  // depth: u16 or f32 mm at the depth camera's size; colour: config.registration.colour_format at
  // the colour camera's size; both Images on this executor (wrap host memory to avoid copies).
  // The result lives in the plan until the next process(); warm frames allocate nothing.
  const Detections& process(const Image& depth, const Image& colour);
  // The same from host memory. The CPU backend reads it in place (no copy; it is only read, and no
  // work on it is left queued when this returns or throws), and warm frames on the same buffers
  // allocate nothing; OpenCL copies it into device images the plan owns. The views are checked as
  // Executor::wrap and upload check them.
  const Detections& process(const ConstHostView& depth, const ConstHostView& colour);

  void set_pose(const Eigen::Isometry3f& robot_from_camera);
  // field <- robot from the robot's localisation (field frame: origin at the centre spot, x along
  // the length); enables the field filter. clear_field_pose() disables it.
  void set_field_pose(const Eigen::Isometry3f& field_from_robot);
  void clear_field_pose() { has_field_pose_ = false; }
  const Eigen::Isometry3f& pose() const { return pose_; }
  const Executor& executor() const { return executor_; }
  const PerceptionConfig& config() const { return config_; }
  const Lut& lut() const { return lut_; }
  const RegistrationPlan& registration() const { return registration_; }
  const BallDetector& ball_detector() const { return balls_; }
  const ObstacleDetector& obstacle_detector() const { return obstacles_; }

 private:
  Executor executor_;
  StageTimer timer_;
  PerceptionConfig config_;
  Lut lut_;
  DeviceLut device_lut_;
  Eigen::Isometry3f pose_;
  Eigen::Isometry3f field_from_robot_ = Eigen::Isometry3f::Identity();
  bool has_field_pose_ = false;
  RegistrationPlan registration_;
  BallDetector balls_;
  ObstacleDetector obstacles_;
  // OpenCL: the device copies of host input. CPU: the wrapped host views, reused while the caller
  // passes the same buffers (depth_wrapped_, colour_wrapped_ are the views they wrap).
  Image depth_upload_, colour_upload_;
  ConstHostView depth_wrapped_, colour_wrapped_;
  Detections detections_;
};

}  // namespace parvis
