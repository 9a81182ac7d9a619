// The obstacle kernels on real Kinect v2 frames (SUN RGB-D kv2, registered depth, intrinsics and a
// gravity rotation): with the camera pose from the gravity rotation, the floor falls below the first
// band edge and the labelled furniture shows up as object cells inside its boxes' ground footprints.
#ifdef PARVIS_DATA_DIR
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "backends.hpp"
#include "parvis/height_histogram.hpp"
#include "parvis/object_points.hpp"
#include "test_images.hpp"

using parvis::PixelFormat;
using parvis_test::HostImage;

namespace {

struct Box {
  std::string name;
  Eigen::Vector3f centre;  // upright frame, metres
  float half_w, half_l, half_h;
  Eigen::Vector2f heading;
};

struct Frame {
  cv::Mat depth;          // u16 mm
  Eigen::Matrix3f rtilt;  // upright (x right, y forward, z up) <- (X, Z, -Y) of the optical frame
  std::vector<Box> boxes;
};

Frame load_frame(const std::string& id) {
  Frame f;
  f.depth =
      cv::imread(parvis_test::data_path("sunrgbd_kv2/depth_mm_reconstructed/" + id + ".png"), cv::IMREAD_UNCHANGED);
  std::ifstream calib(parvis_test::data_path("sunrgbd_kv2/calib/" + id + ".txt"));
  float v[9];
  for (float& x : v) calib >> x;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) f.rtilt(r, c) = v[3 * c + r];  // column-major in the file
  std::ifstream label(parvis_test::data_path("sunrgbd_kv2/label/" + id + ".txt"));
  std::string line;
  while (std::getline(label, line)) {
    std::istringstream in(line);
    Box b;
    float box2d[4];
    in >> b.name >> box2d[0] >> box2d[1] >> box2d[2] >> box2d[3] >> b.centre.x() >> b.centre.y() >> b.centre.z() >>
        b.half_w >> b.half_l >> b.half_h >> b.heading.x() >> b.heading.y();
    if (in) f.boxes.push_back(b);
  }
  return f;
}

// Optical frame (X right, Y down, Z forward) -> the export's camera frame (X, Z, -Y) -> upright ->
// robot (x = upright y, y = -upright x, z = upright z + camera height).
Eigen::Isometry3f pose_from_gravity(const Eigen::Matrix3f& rtilt, float camera_height_mm) {
  Eigen::Matrix3f optical_to_export, upright_to_robot;
  optical_to_export << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  upright_to_robot << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() = upright_to_robot * rtilt * optical_to_export;
  pose.translation() = Eigen::Vector3f(0, 0, camera_height_mm);
  return pose;
}

// Back-projection with K fx = fy = 529.5, cx = 365, cy = 265 in 1-based pixels.
HostImage back_project(const cv::Mat& depth) {
  HostImage cloud(depth.cols, depth.rows, PixelFormat::xyz_f32, 24);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      float* p = cloud.row<float>(v) + 3 * u;
      const float z = depth.at<std::uint16_t>(v, u);
      if (z == 0) {
        p[0] = p[1] = p[2] = nan;
        continue;
      }
      p[0] = (static_cast<float>(u) - 364.0f) * z / 529.5f;
      p[1] = (static_cast<float>(v) - 264.0f) * z / 529.5f;
      p[2] = z;
    }
  return cloud;
}

// The floor is the densest 10 mm layer among the lowest points: its height below the camera.
float estimate_camera_height(const HostImage& cloud, const Eigen::Isometry3f& level_pose) {
  std::vector<int> layers(400, 0);  // z from -4000 to 0 mm below the camera
  for (int y = 0; y < cloud.height(); ++y)
    for (int x = 0; x < cloud.width(); ++x) {
      const float* p = cloud.row<float>(y) + 3 * x;
      if (!std::isfinite(p[0])) continue;
      const float z = (level_pose * Eigen::Vector3f(p[0], p[1], p[2])).z();
      const int k = static_cast<int>(std::floor((z + 4000.0f) / 10.0f));
      if (k >= 0 && k < 400) ++layers[static_cast<std::size_t>(k)];
    }
  const auto densest = std::max_element(layers.begin(), layers.begin() + 320);  // below -800 mm
  return -(static_cast<float>(densest - layers.begin()) * 10.0f + 5.0f - 4000.0f);
}

bool inside_footprint(const Box& box, const Eigen::Vector2f& upright, float margin) {
  const Eigen::Vector2f axis = box.heading.normalized();
  const Eigen::Vector2f d = upright - box.centre.head<2>();
  return std::abs(d.dot(axis)) <= box.half_l + margin &&
         std::abs(-d.x() * axis.y() + d.y() * axis.x()) <= box.half_w + margin;
}

// Of the points within 100 mm of z = 0 and at least 200 mm away from every labelled box, the
// fraction below the first band edge (30 mm).
double floor_fraction_below_edge(const HostImage& cloud, const Eigen::Isometry3f& pose, const std::vector<Box>& boxes) {
  std::size_t near_floor = 0, below_edge = 0;
  for (int y = 0; y < cloud.height(); ++y)
    for (int x = 0; x < cloud.width(); ++x) {
      const float* p = cloud.row<const float>(y) + 3 * x;
      if (!std::isfinite(p[0])) continue;
      const Eigen::Vector3f q = pose * Eigen::Vector3f(p[0], p[1], p[2]);
      if (std::abs(q.z()) >= 100.0f) continue;
      const Eigen::Vector2f upright(-q.y() / 1000.0f, q.x() / 1000.0f);
      bool in_box = false;
      for (const Box& box : boxes) in_box = in_box || inside_footprint(box, upright, 0.2f);
      if (in_box) continue;
      ++near_floor;
      below_edge += q.z() < 30.0f ? 1 : 0;
    }
  return near_floor == 0 ? 0.0 : static_cast<double>(below_edge) / static_cast<double>(near_floor);
}

class ObstacleRealDataTest : public parvis_test::BackendTest {};

TEST_P(ObstacleRealDataTest, FloorBelowFirstEdgeAndFurnitureInsideItsBoxes) {
  for (const char* id : {"000001", "000002"}) {
    const Frame frame = load_frame(id);
    ASSERT_FALSE(frame.depth.empty()) << id;
    ASSERT_FALSE(frame.boxes.empty()) << id;
    const HostImage cloud = back_project(frame.depth);
    const float height = estimate_camera_height(cloud, pose_from_gravity(frame.rtilt, 0.0f));
    const Eigen::Isometry3f pose = pose_from_gravity(frame.rtilt, height);
    if (std::string(id) == "000001") {
      EXPECT_NEAR(height, 1220.0f, 30.0f);  // README: floor at z ~ -1.22 m
    }

    // The floor lies below the first band edge; the same test with the gravity rotation applied
    // the wrong way round (a tilted floor) fails it clearly, so the check has teeth.
    const double floor_ok = floor_fraction_below_edge(cloud, pose, frame.boxes);
    const Eigen::Isometry3f wrong = pose_from_gravity(frame.rtilt.transpose(), height);
    const double floor_wrong = floor_fraction_below_edge(cloud, wrong, frame.boxes);
    EXPECT_GE(floor_ok, 0.88) << id;
    EXPECT_LT(floor_wrong, floor_ok - 0.1) << id;

    const parvis::GroundGrid grid;
    parvis::HeightHistogramPlan plan(grid);
    std::vector<parvis::Image> bands;
    for (int k = 0; k < 3; ++k) bands.push_back(ex().allocate(grid.cols, grid.rows, PixelFormat::u32));
    plan.run(ex(), ex().upload(cloud.view()), pose, bands);
    const parvis::Image classes = ex().allocate(grid.cols, grid.rows, PixelFormat::u8);
    const parvis::Image objects = ex().allocate(grid.cols, grid.rows, PixelFormat::u8);
    parvis::object_points(ex(), bands, grid, pose.translation().x(), pose.translation().y(), {}, classes, objects);
    HostImage class_host(grid.cols, grid.rows, PixelFormat::u8), object_host(grid.cols, grid.rows, PixelFormat::u8);
    ex().download(classes, class_host.view());
    ex().download(objects, object_host.view());

    // Occupied cells (any class but none) cover every box's footprint in part, and most of them lie
    // inside some box (the rest are walls and unlabelled things).
    std::size_t occupied = 0, occupied_in_boxes = 0;
    std::vector<std::size_t> footprint(frame.boxes.size(), 0), hits(frame.boxes.size(), 0);
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const float x = grid.x_max - (r + 0.5f) * grid.cell, y = grid.y_max - (c + 0.5f) * grid.cell;
        const Eigen::Vector2f upright(-y / 1000.0f, x / 1000.0f);
        const std::uint8_t code = class_host.row<std::uint8_t>(r)[c];
        ASSERT_LE(code, 4);
        ASSERT_EQ(object_host.row<std::uint8_t>(r)[c], code == 2 || code == 3 ? 1 : 0);
        const bool object = code != 0;
        occupied += object;
        bool in_any = false;
        for (std::size_t b = 0; b < frame.boxes.size(); ++b) {
          const bool inside = inside_footprint(frame.boxes[b], upright, 0.0f);
          footprint[b] += inside;
          hits[b] += inside && object;
          in_any = in_any || inside;
        }
        occupied_in_boxes += object && in_any;
      }
    for (std::size_t b = 0; b < frame.boxes.size(); ++b) {
      ASSERT_GT(footprint[b], 50u) << id << " " << frame.boxes[b].name;
      EXPECT_GE(static_cast<double>(hits[b]), 0.1 * static_cast<double>(footprint[b]))
          << id << " " << frame.boxes[b].name << ": " << hits[b] << " of " << footprint[b] << " cells";
    }
    EXPECT_GE(static_cast<double>(occupied_in_boxes), 0.5 * static_cast<double>(occupied)) << id;
  }
}

PARVIS_INSTANTIATE_BACKENDS(ObstacleRealDataTest);

}  // namespace
#endif
