// The README's main job until the detection pipelines land: renders a small field scene itself
// (green carpet, white lines, an orange ball), builds a LUT from HSV boxes, segments the picture
// on the chosen backend and writes the class mask as a PNG.
//
//   parvis_demo [--backend cpu|opencl|auto] [--out DIR]
#include <cstdio>
#include <cstring>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "parvis/error.hpp"
#include "parvis/lut_segment.hpp"

namespace {

cv::Mat field_scene() {
  cv::Mat image(1080, 1920, CV_8UC3, cv::Scalar(40, 140, 40));  // BGR carpet green
  for (int x = 0; x < image.cols; x += 97)                       // carpet texture stripes
    cv::rectangle(image, {x, 0, 40, image.rows}, cv::Scalar(35, 128, 36), cv::FILLED);
  cv::line(image, {0, 700}, {1920, 640}, cv::Scalar(235, 235, 235), 18);
  cv::circle(image, {960, 640}, 260, cv::Scalar(235, 235, 235), 14);
  cv::circle(image, {1300, 560}, 70, cv::Scalar(20, 110, 245), cv::FILLED);  // orange ball
  cv::circle(image, {1280, 540}, 25, cv::Scalar(90, 170, 255), cv::FILLED);  // highlight
  return image;
}

}  // namespace

int main(int argc, char** argv) {
  std::string backend = "auto", out = ".";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--backend" || arg == "--out") && i + 1 < argc) {
      (arg == "--backend" ? backend : out) = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--backend cpu|opencl|auto] [--out DIR]\n", argv[0]);
      return 2;
    }
  }
  try {
    const parvis::Executor ex(backend);
    std::printf("backend: %s\n", ex.description().c_str());

    parvis::Lut lut;  // BGR, 6/6/6 bits
    lut.add_hsv_class("ball", {{0, 22, 120, 255, 100, 255}});
    lut.add_hsv_class("field", {{40, 80, 80, 255, 60, 255}});
    lut.add_hsv_class("line", {{0, 179, 0, 40, 190, 255}});
    const parvis::DeviceLut device_lut(ex, lut);

    cv::Mat scene = field_scene();
    const parvis::Image colour = ex.upload({scene.data, scene.cols, scene.rows, scene.step[0], parvis::PixelFormat::bgr8});
    const parvis::Image classes = ex.allocate(scene.cols, scene.rows, parvis::PixelFormat::u8);
    ex.warm_up();
    ex.set_profiling(true);
    parvis::lut_segment(ex, colour, device_lut, classes);
    cv::Mat mask(scene.rows, scene.cols, CV_8UC1);
    ex.download(classes, {mask.data, mask.cols, mask.rows, mask.step[0], parvis::PixelFormat::u8});
    for (const auto& t : ex.take_timings()) std::printf("stage %-12s %.3f ms\n", t.stage.c_str(), t.milliseconds);

    // One colour per class for the picture; counts per class for the console.
    const cv::Vec3b paint[3] = {{0, 128, 255}, {0, 160, 0}, {255, 255, 255}};
    cv::Mat picture(scene.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    int counts[3] = {0, 0, 0};
    for (int y = 0; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x)
        for (int k = 0; k < 3; ++k)
          if (mask.at<std::uint8_t>(y, x) & (1 << k)) {
            picture.at<cv::Vec3b>(y, x) = paint[k];
            ++counts[k];
            break;
          }
    for (int k = 0; k < 3; ++k)
      std::printf("class %-6s %8d pixels\n", lut.class_names()[static_cast<std::size_t>(k)].c_str(), counts[k]);
    const std::string scene_path = out + "/scene.png", mask_path = out + "/class_mask.png";
    if (!cv::imwrite(scene_path, scene) || !cv::imwrite(mask_path, picture)) {
      std::fprintf(stderr, "error: cannot write into %s\n", out.c_str());
      return 1;
    }
    std::printf("wrote %s and %s\n", scene_path.c_str(), mask_path.c_str());
  } catch (const parvis::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
