// camera_pose_warnings (parvis/pose.hpp): each likely mistake is named, and a sane mounting gives none.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "parvis/error.hpp"
#include "parvis/pose.hpp"

namespace {

std::string joined(const std::vector<std::string>& warnings) {
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  return all;
}

TEST(CameraPoseWarnings, SaneMountingsGiveNone) {
  // NuBot's Kinect (700 mm, looking 15 degrees down), a level camera, a humanoid head looking 60 degrees down.
  for (const float pitch : {0.26f, 0.0f, -0.3f, 1.05f, 1.57f})
    EXPECT_TRUE(parvis::camera_pose_warnings(parvis::robot_from_camera(0, 0, 700, 0.4f, pitch, 0.1f)).empty())
        << pitch << ": " << joined(parvis::camera_pose_warnings(parvis::robot_from_camera(0, 0, 700, 0, pitch, 0)));
  EXPECT_TRUE(parvis::camera_pose_warnings(parvis::robot_from_camera(0, 0, 50, 0, 0, 0)).empty());
}

TEST(CameraPoseWarnings, EachMistakeIsNamed) {
  const auto warnings = [](float height, float pitch, float roll) {
    return joined(parvis::camera_pose_warnings(parvis::robot_from_camera(0, 0, height, 0, pitch, roll)));
  };
  EXPECT_NE(warnings(-700, 0.26f, 0).find("700 mm under the floor"), std::string::npos) << warnings(-700, 0.26f, 0);
  EXPECT_NE(warnings(0.7f, 0.26f, 0).find("metres where millimetres are expected"), std::string::npos);
  EXPECT_NE(warnings(49, 0.26f, 0).find("metres where millimetres"), std::string::npos);
  // -0.26 rad is 15 degrees up: allowed (a ball above the camera); -1.0 rad is 57 degrees up.
  EXPECT_EQ(warnings(700, -0.26f, 0), "");
  EXPECT_NE(warnings(700, -1.0f, 0).find("57 degrees above the horizon"), std::string::npos) << warnings(700, -1.0f, 0);
  EXPECT_NE(warnings(700, 0.26f, 3.0f).find("upside down"), std::string::npos);
  EXPECT_EQ(warnings(700, 0.26f, 1.5f), "");  // on its side, not upside down
  // Two mistakes at once: two sentences.
  EXPECT_EQ(parvis::camera_pose_warnings(parvis::robot_from_camera(0, 0, -1, 0, -1.2f, 0)).size(), 2u);
  EXPECT_EQ(parvis::camera_pose_warnings(parvis::robot_from_camera(0, 0, 0.5f, 0, 0.2f, 3.1f)).size(), 2u);
}

TEST(CameraPoseWarnings, RefusesAPoseThatIsNotRigid) {
  Eigen::Isometry3f scaled = parvis::robot_from_camera(0, 0, 700, 0, 0.26f, 0);
  scaled.linear() *= 2.0f;
  EXPECT_THROW(parvis::camera_pose_warnings(scaled), parvis::Error);
}

}  // namespace
