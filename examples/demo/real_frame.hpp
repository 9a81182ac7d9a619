#pragma once
// The demo's real-frame mode: a depth image, a colour image and the camera that took them, in any of
// the forms teams have them, turned into a CameraModel at the images' own sizes; and the --pose text
// checked for the unit and sign mistakes that otherwise give plausible nonsense.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <sys/stat.h>

#include "parvis/camera_model.hpp"
#include "parvis/error.hpp"
#include "parvis/pose.hpp"

namespace parvis_demo {

[[noreturn]] inline void fail(const std::string& message) { parvis::detail::throw_error(message); }

// A number as a person writes it (1.2, not 1.200000).
inline std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

inline bool is_directory(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

inline bool exists(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0;
}

// Comma-separated numbers; `option` names the flag in errors.
inline std::vector<double> parse_numbers(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v))
      fail(option + ": '" + item + "' is not a number (in '" + text + "')");
    values.push_back(v);
  }
  return values;
}

// Every number in a text file (whitespace or commas between them).
inline std::vector<double> read_numbers(const std::string& path, const std::string& option) {
  std::ifstream in(path);
  if (!in) fail(option + ": cannot read " + path);
  std::vector<double> values;
  for (std::string word; in >> word;) {
    std::stringstream parts(word);
    for (std::string item; std::getline(parts, item, ',');) {
      if (item.empty()) continue;
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (end == item.c_str() || *end != '\0' || !std::isfinite(v))
        fail(option + ": " + path + " holds '" + item + "', which is not a number");
      values.push_back(v);
      if (values.size() > 64) fail(option + ": " + path + " holds more than 64 numbers; expected a 3x3 K");
    }
  }
  return values;
}

// Pinhole intrinsics for an image of width x height, from "fx,fy,cx,cy" or from a file holding a 3x3
// K (row-major as OpenCV and RealSense print it, or column-major as SUN RGB-D stores it) or a SUN
// RGB-D calib file (Rtilt, then K).
inline parvis::PinholeCamera parse_intrinsics(const std::string& text, const std::string& option, int width,
                                              int height) {
  std::vector<double> v;
  std::string form;
  if (exists(text)) {
    v = read_numbers(text, option);
    if (v.size() == 18) v.erase(v.begin(), v.begin() + 9);  // SUN RGB-D: Rtilt first
    if (v.size() != 9) fail(option + ": " + text + " holds " + std::to_string(v.size()) + " numbers; expected a 3x3 K");
    const bool row_major = v[1] == 0 && v[3] == 0 && v[6] == 0 && v[7] == 0 && v[8] == 1;
    const bool column_major = v[1] == 0 && v[2] == 0 && v[3] == 0 && v[5] == 0 && v[8] == 1;
    if (row_major)
      v = {v[0], v[4], v[2], v[5]};
    else if (column_major)
      v = {v[0], v[4], v[6], v[7]};
    else
      fail(option + ": " + text + " is not a pinhole K (fx 0 cx / 0 fy cy / 0 0 1, in either order)");
    form = text + (row_major ? " (K, row-major)" : " (K, column-major)");
  } else {
    v = parse_numbers(text, option);
    if (v.size() != 4) fail(option + ": expected fx,fy,cx,cy or a file with a 3x3 K, got '" + text + "'");
    form = "fx,fy,cx,cy";
  }
  parvis::PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = static_cast<float>(v[0]);
  c.fy = static_cast<float>(v[1]);
  c.cx = static_cast<float>(v[2]);
  c.cy = static_cast<float>(v[3]);
  if (!(c.fx > 0 && c.fy > 0)) fail(option + ": the focal lengths must be positive, got " + text);
  if (c.cx < 0 || c.cx > width || c.cy < 0 || c.cy > height)
    fail(option + ": the principal point (" + number(c.cx) + ", " + number(c.cy) + ") lies outside the " +
         std::to_string(width) + "x" + std::to_string(height) + " image: intrinsics of another resolution?");
  std::printf("%s: %s for %dx%d: fx %.1f fy %.1f cx %.1f cy %.1f\n", option.c_str(), form.c_str(), width, height, c.fx,
              c.fy, c.cx, c.cy);
  return c;
}

struct CameraOptions {
  std::string camera, intrinsics, colour_intrinsics, extrinsic;
};

// The camera model of a real frame whose images are depth_size and colour_size.
inline parvis::CameraModel load_camera(const CameraOptions& o, cv::Size depth_size, cv::Size colour_size) {
  const bool pinhole = !o.intrinsics.empty();
  if (pinhole == !o.camera.empty()) fail("a real frame needs exactly one of --camera and --intrinsics");
  if (!pinhole && (!o.colour_intrinsics.empty() || !o.extrinsic.empty()))
    fail("--colour-intrinsics and --extrinsic go with --intrinsics, not with --camera");
  if (pinhole) {
    parvis::GenericRgbdRig rig;
    rig.depth = parse_intrinsics(o.intrinsics, "--intrinsics", depth_size.width, depth_size.height);
    if (o.colour_intrinsics.empty()) {
      if (colour_size != depth_size)
        fail("--intrinsics alone means a registered pair (colour aligned to depth), but depth is " +
             std::to_string(depth_size.width) + "x" + std::to_string(depth_size.height) + " and colour " +
             std::to_string(colour_size.width) + "x" + std::to_string(colour_size.height) +
             ": give --colour-intrinsics and --extrinsic too");
      rig.colour = rig.depth;
      std::printf("camera: a registered pair, one pinhole model for depth and colour\n");
    } else {
      rig.colour = parse_intrinsics(o.colour_intrinsics, "--colour-intrinsics", colour_size.width, colour_size.height);
    }
    if (!o.extrinsic.empty()) {
      const std::vector<double> e = parse_numbers(o.extrinsic, "--extrinsic");
      if (e.size() != 12) fail("--extrinsic: expected 12 numbers (R row-major, then t in mm), got " + o.extrinsic);
      for (int i = 0; i < 9; ++i) rig.rotation[i] = static_cast<float>(e[i]);
      for (int i = 0; i < 3; ++i) rig.translation_mm[i] = static_cast<float>(e[9 + i]);
      const float t =
          std::sqrt(rig.translation_mm[0] * rig.translation_mm[0] + rig.translation_mm[1] * rig.translation_mm[1] +
                    rig.translation_mm[2] * rig.translation_mm[2]);
      if (t > 0 && t < 1)
        fail("--extrinsic: the translation is " + number(t) +
             " long: metres where millimetres are expected? (a Kinect v2's is about 52 mm)");
    } else if (!o.colour_intrinsics.empty()) {
      std::printf("--extrinsic: assuming colour and depth share one optical centre (identity)\n");
    }
    return parvis::CameraModel(rig);
  }
  if (!exists(o.camera)) fail("--camera: " + o.camera + " does not exist");
  if (is_directory(o.camera)) {
    std::printf("camera: iai_kinect2 calibration %s at the images' sizes, depth %dx%d, colour %dx%d\n",
                o.camera.c_str(), depth_size.width, depth_size.height, colour_size.width, colour_size.height);
    return parvis::CameraModel(parvis::GenericRgbdRig::load_iai_kinect2(o.camera, depth_size.width, depth_size.height,
                                                                        colour_size.width, colour_size.height));
  }
  using K = parvis::KinectV2Params;
  if (depth_size != cv::Size(K::depth_width, K::depth_height) ||
      colour_size != cv::Size(K::colour_width, K::colour_height))
    fail("--camera " + o.camera + ": the Kinect v2 factory model takes 512x424 depth and 1920x1080 colour, got " +
         std::to_string(depth_size.width) + "x" + std::to_string(depth_size.height) + " and " +
         std::to_string(colour_size.width) + "x" + std::to_string(colour_size.height) +
         "; for other sizes give an iai_kinect2 folder or --intrinsics");
  std::printf("camera: Kinect v2 factory parameters %s\n", o.camera.c_str());
  return parvis::CameraModel(K::load(o.camera));
}

// "x,y,height,yaw,pitch,roll" in mm and radians. Refuses the mistakes that parse: a count other than
// six, a height in metres or below the floor, angles in degrees.
inline Eigen::Isometry3f parse_pose(const std::string& text) {
  const std::vector<double> v = parse_numbers(text, "--pose");
  if (v.size() != 6)
    fail("--pose: expected 6 values x,y,height,yaw,pitch,roll (mm, radians), got " + std::to_string(v.size()) +
         " in '" + text + "'");
  const double height = v[2], yaw = v[3], pitch = v[4], roll = v[5];
  if (height <= 0) fail("--pose: the height " + number(height) + " mm puts the camera at or under the floor");
  if (height < 10)
    fail("--pose: a height of " + number(height) + " mm: --pose takes millimetres (" + number(height) + " m is " +
         number(height * 1000) + " mm)");
  const auto degrees_hint = [](double a) {
    return " (--pose takes radians: " + number(a) + " degrees is " + number(a * M_PI / 180) + " rad)";
  };
  if (std::abs(pitch) > M_PI / 2 + 1e-6)
    fail("--pose: the pitch " + number(pitch) + " is beyond +-90 degrees (+-1.571 rad)" + degrees_hint(pitch));
  if (std::abs(yaw) > 2 * M_PI) fail("--pose: the yaw " + number(yaw) + " is beyond one turn" + degrees_hint(yaw));
  if (std::abs(roll) > M_PI) fail("--pose: the roll " + number(roll) + " is beyond +-180 degrees" + degrees_hint(roll));
  return parvis::robot_from_camera(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(height),
                                   static_cast<float>(yaw), static_cast<float>(pitch), static_cast<float>(roll));
}

}  // namespace parvis_demo
