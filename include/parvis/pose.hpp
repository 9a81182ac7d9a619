#pragma once
// The camera pose `robot <- camera` (SPEC section 0) from how the camera is mounted on the robot.
// Camera frame: optical (X right, Y down, Z forward). Robot frame: x forward, y left, z up, origin on
// the ground under the robot, millimetres.

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace parvis {

// With zero angles the optical axis points along robot +x, camera X (right) along robot -y and camera
// Y (down) along robot -z. The rotations then apply in the order yaw (about robot z, positive turns
// the camera to the left), pitch (positive looks down) and roll (about the optical axis, positive
// turns the image clockwise as the camera sees it, i.e. right-handed about the forward axis):
// R = Rz(yaw) * Ry(pitch) * Rx(roll) * R0. The translation is (x, y, height).
// Non-finite arguments raise parvis::Error naming the argument.
Eigen::Isometry3f robot_from_camera(float x, float y, float height, float yaw, float pitch, float roll);

// Likely mistakes in a robot <- camera pose, one sentence each naming the mistake, for tools to show
// before a run that would otherwise give plausible nonsense. Found when:
//  - the camera is under the floor (height < 0);
//  - it is less than 50 mm above the floor (a height in metres where millimetres are expected);
//  - the optical axis points more than 45 degrees above the horizon (looking at the sky: a pitch of
//    the wrong sign);
//  - the image's down direction points upwards (upside down: a roll near 180 degrees).
// Empty when none applies. A non-rigid or non-finite pose raises parvis::Error.
std::vector<std::string> camera_pose_warnings(const Eigen::Isometry3f& robot_from_camera);

}  // namespace parvis
