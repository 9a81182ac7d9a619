// Both pipelines over one frame (parvis/perception.hpp).
#include "parvis/perception.hpp"

#include <algorithm>

#include "parvis/error.hpp"
#include "runtime/pose_check.hpp"

namespace parvis {

using detail::require;

namespace {

std::uint8_t class_bits_of(const Lut& lut, const std::vector<std::string>& names) {
  require(!names.empty(), "Perception", "config.ball_classes", "is empty");
  std::uint8_t bits = 0;
  for (const auto& name : names) {
    const auto& known = lut.class_names();
    const bool found = std::find(known.begin(), known.end(), name) != known.end();
    require(found, "Perception", "config.ball_classes",
            [&] { return std::string("names '" + name + "', which the LUT does not have"); });
    bits = static_cast<std::uint8_t>(bits | (1u << lut.class_index(name)));
  }
  return bits;
}

// The ball detector's config as Perception runs it: the LUT bits of its ball classes, and clouds
// mirrored when the model is the Kinect v2 factory model (it works on libfreenect2's mirrored
// images, SPEC 1a).
BallDetectorConfig ball_config(BallDetectorConfig ball, std::uint8_t bits, const CameraModel& model) {
  ball.class_bits = bits;
  ball.mirrored_cloud = model.is_kinect_v2();
  return ball;
}

ObstacleDetectorConfig obstacle_config(ObstacleDetectorConfig obstacles, const CameraModel& model) {
  obstacles.mirrored_cloud = model.is_kinect_v2();
  return obstacles;
}

}  // namespace

Perception::Perception(const Executor& executor, const CameraModel& model, const Lut& lut,
                       const Eigen::Isometry3f& robot_from_camera, PerceptionConfig config)
    : executor_(executor),
      timer_(executor),
      config_(std::move(config)),
      lut_(lut),
      device_lut_(executor, lut),
      pose_(robot_from_camera),
      registration_(executor, model, config_.registration),
      balls_(executor, model.depth_width(), model.depth_height(), model.depth_camera().fx,
             ball_config(config_.ball, class_bits_of(lut, config_.ball_classes), model)),
      obstacles_(executor, obstacle_config(config_.obstacles, model)) {
  config_.ball = balls_.config();
  config_.obstacles = obstacles_.config();
  require(format_matches_order(config_.registration.colour_format, lut.order()), "Perception", "lut", [&] {
    return std::string(std::string("was built for ") + (lut.order() == ChannelOrder::bgr ? "BGR" : "RGB") +
                       " but the colour format is " + to_string(config_.registration.colour_format));
  });
  set_pose(robot_from_camera);
}

void Perception::set_pose(const Eigen::Isometry3f& robot_from_camera) {
  detail::require_rigid_pose(robot_from_camera, "Perception::set_pose", "robot_from_camera");
  pose_ = robot_from_camera;
}

void Perception::set_field_pose(const Eigen::Isometry3f& field_from_robot) {
  detail::require_rigid_pose(field_from_robot, "Perception::set_field_pose", "field_from_robot");
  field_from_robot_ = field_from_robot;
  has_field_pose_ = true;
}

const Detections& Perception::process(const Image& depth, const Image& colour) {
  // The frame's own timer: other threads on a shared executor are not timed into it, and a frame
  // that fails part way stops it here, so the next frame starts from an empty record.
  struct StopOnExit {
    StageTimer& timer;
    ~StopOnExit() {
      try {
        timer.stop();
      } catch (const Error&) {
        // Only a timer started after this one and still running could refuse; it is not ours.
      }
    }
  };
  if (config_.profile) timer_.start();
  StopOnExit stop{timer_};
  registration_.run(depth, colour, device_lut_);
  Detections& out = detections_;
  out.balls = balls_.detect(registration_.class_mask(), registration_.point_cloud(), pose_);  // reuses capacity
  out.obstacles = obstacles_.detect(registration_.point_cloud(), pose_);
  auto is_a_ball = [&](const ObstacleDetection& o) {
    for (const auto& b : out.balls)
      if ((o.position - b.robot.head<2>()).norm() < config_.ball_obstacle_radius_mm) return true;
    return false;
  };
  auto off_the_field = [&](const ObstacleDetection& o) {
    if (!has_field_pose_) return false;
    const Eigen::Vector3f p = field_from_robot_ * Eigen::Vector3f(o.position.x(), o.position.y(), 0.0f);
    return std::abs(p.x()) > 0.5f * config_.field_length_mm + config_.field_margin_mm ||
           std::abs(p.y()) > 0.5f * config_.field_width_mm + config_.field_margin_mm;
  };
  out.obstacles.erase(std::remove_if(out.obstacles.begin(), out.obstacles.end(),
                                     [&](const ObstacleDetection& o) { return is_a_ball(o) || off_the_field(o); }),
                      out.obstacles.end());
  timer_.stop();
  if (config_.profile)
    timer_.take(out.stages);
  else
    out.stages.clear();
  return out;
}

const Detections& Perception::process(const ConstHostView& depth, const ConstHostView& colour) {
  validate_view(depth, "Perception::process", "depth");
  validate_view(colour, "Perception::process", "colour");
  if (executor_.backend() == Backend::cpu) {
    // The CPU backend reads host memory where it lies: copying the 7 MB of a Kinect frame cost more
    // than the registration's map pass. The kernels only read their inputs, so the const views are
    // wrapped as they are; nothing queued may still read them once this returns, normally or not.
    // A capture loop hands the same buffers every frame: their wrapped images are kept and reused.
    const auto wrapped = [this](const ConstHostView& view, ConstHostView& last, Image& image) -> const Image& {
      if (image.empty() || view.data != last.data || view.width != last.width || view.height != last.height ||
          view.stride != last.stride || view.format != last.format) {
        image = executor_.wrap(
            HostView{const_cast<std::uint8_t*>(view.data), view.width, view.height, view.stride, view.format});
        last = view;
      }
      return image;
    };
    const Image& depth_image = wrapped(depth, depth_wrapped_, depth_upload_);
    const Image& colour_image = wrapped(colour, colour_wrapped_, colour_upload_);
    try {
      const Detections& out = process(depth_image, colour_image);
      executor_.finish();
      return out;
    } catch (...) {
      try {
        executor_.finish();
      } catch (const Error&) {
        // The frame's own failure is the one to report.
      }
      throw;
    }
  }
  if (depth_upload_.empty() || depth_upload_.width() != depth.width || depth_upload_.height() != depth.height ||
      depth_upload_.format() != depth.format)
    depth_upload_ = executor_.allocate(depth.width, depth.height, depth.format);
  if (colour_upload_.empty() || colour_upload_.width() != colour.width || colour_upload_.height() != colour.height ||
      colour_upload_.format() != colour.format)
    colour_upload_ = executor_.allocate(colour.width, colour.height, colour.format);
  executor_.upload(depth, depth_upload_);
  executor_.upload(colour, colour_upload_);
  return process(depth_upload_, colour_upload_);
}

}  // namespace parvis
