// The SPEC 0 helper that turns a camera mounting (position, yaw, pitch, roll) into robot <- camera.
#include "parvis/pose.hpp"

#include <cmath>

#include "parvis/error.hpp"
#include "runtime/pose_check.hpp"

namespace parvis {

Eigen::Isometry3f robot_from_camera(float x, float y, float height, float yaw, float pitch, float roll) {
  const char* fn = "robot_from_camera";
  const std::pair<const char*, float> arguments[] = {{"x", x},     {"y", y},         {"height", height},
                                                     {"yaw", yaw}, {"pitch", pitch}, {"roll", roll}};
  for (const auto& argument : arguments)
    detail::require(std::isfinite(argument.second), fn, argument.first,
                    [&] { return "must be finite, got " + std::to_string(argument.second); });

  // Columns: where the camera's X, Y and Z axes point in the robot frame with zero angles.
  Eigen::Matrix3f optical_to_robot;
  optical_to_robot << 0, 0, 1,  //
      -1, 0, 0,                 //
      0, -1, 0;
  // A positive rotation about the robot's left (y) axis tips the forward axis down: pitch > 0 looks down.
  const Eigen::Matrix3f rotation =
      (Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(pitch, Eigen::Vector3f::UnitY()) *
       Eigen::AngleAxisf(roll, Eigen::Vector3f::UnitX()))
          .toRotationMatrix() *
      optical_to_robot;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3f(x, y, height);
  return pose;
}

std::vector<std::string> camera_pose_warnings(const Eigen::Isometry3f& robot_from_camera) {
  detail::require_rigid_pose(robot_from_camera, "camera_pose_warnings", "robot_from_camera");
  std::vector<std::string> warnings;
  const float height = robot_from_camera.translation().z();
  if (height < 0)
    warnings.push_back("the camera is " + std::to_string(std::lround(-height)) + " mm under the floor");
  else if (height < 50)
    warnings.push_back("the camera is only " + std::to_string(height) +
                       " mm above the floor: a height in metres where millimetres are expected?");
  const Eigen::Vector3f optical_axis = robot_from_camera.linear().col(2),
                        image_down = robot_from_camera.linear().col(1);
  if (optical_axis.z() > std::sin(static_cast<float>(M_PI) / 4))
    warnings.push_back(
        "the camera looks " + std::to_string(std::lround(std::asin(optical_axis.z()) * 180 / M_PI)) +
        " degrees above the horizon, at the sky: a pitch of the wrong sign? (positive pitch looks down)");
  if (image_down.z() > 0)
    warnings.push_back("the image is upside down (its down direction points up): a roll near 180 degrees?");
  return warnings;
}

}  // namespace parvis
