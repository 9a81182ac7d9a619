#pragma once
// `parvis_lut render` and `info`: what a table makes of an image, and what a table holds.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "parvis/executor.hpp"
#include "parvis/lut.hpp"
#include "parvis/lut_segment.hpp"

namespace parvis_lut {

// One colour (BGR) per class index, apart from each other and from black ("no class").
inline cv::Scalar class_colour(int k) {
  static const std::array<cv::Scalar, 8> palette = {
      cv::Scalar(0, 140, 255), cv::Scalar(0, 200, 0),   cv::Scalar(0, 230, 230), cv::Scalar(255, 255, 255),
      cv::Scalar(255, 80, 0),  cv::Scalar(255, 0, 255), cv::Scalar(0, 0, 220),   cv::Scalar(255, 255, 0)};
  return palette[static_cast<std::size_t>(k) % palette.size()];
}

struct Segmentation {
  cv::Mat classes;                  // u8: each pixel's class mask (only the chosen class, when one is)
  std::vector<std::int64_t> count;  // pixels per class
  std::int64_t none = 0;            // pixels of no class
  std::int64_t several = 0;         // pixels of more than one class
};

// `image` in the table's channel order (8-bit, 3 channels); `only` = -1 for every class, else the
// one class shown. The class masks are the library's own lut_segment on the CPU backend, so the
// picture is what the pipelines see.
inline Segmentation segment(const parvis::Lut& lut, const cv::Mat& image, int only) {
  const parvis::Executor ex("cpu");
  const parvis::DeviceLut table(ex, lut);
  const parvis::PixelFormat format =
      lut.order() == parvis::ChannelOrder::rgb ? parvis::PixelFormat::rgb8 : parvis::PixelFormat::bgr8;
  const parvis::Image colour = ex.upload({image.data, image.cols, image.rows, image.step[0], format});
  const parvis::Image mask = ex.allocate(image.cols, image.rows, parvis::PixelFormat::u8);
  parvis::lut_segment(ex, colour, table, mask);
  Segmentation s;
  s.classes = cv::Mat(image.size(), CV_8UC1);
  ex.download(mask, {s.classes.data, s.classes.cols, s.classes.rows, s.classes.step[0], parvis::PixelFormat::u8});
  s.count.assign(lut.class_names().size(), 0);
  const std::uint8_t keep = only < 0 ? 0xff : static_cast<std::uint8_t>(1u << only);
  for (int y = 0; y < image.rows; ++y) {
    auto* m = s.classes.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      m[x] = static_cast<std::uint8_t>(m[x] & keep);
      if (m[x] == 0) ++s.none;
      if (m[x] & (m[x] - 1)) ++s.several;
      for (std::size_t k = 0; k < s.count.size(); ++k)
        if (m[x] & (1u << k)) ++s.count[k];
    }
  }
  return s;
}

// The image (BGR) beside the false-colour picture (each pixel the colour of its lowest class,
// black for none), a legend under both.
inline cv::Mat render_picture(const parvis::Lut& lut, const cv::Mat& image_bgr, const Segmentation& s, int only) {
  cv::Mat picture(image_bgr.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < picture.rows; ++y) {
    const auto* m = s.classes.ptr<std::uint8_t>(y);
    auto* out = picture.ptr<cv::Vec3b>(y);
    for (int x = 0; x < picture.cols; ++x) {
      if (m[x] == 0) continue;
      int k = 0;
      while (!(m[x] & (1u << k))) ++k;
      const cv::Scalar c = class_colour(k);
      out[x] =
          cv::Vec3b(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2]));
    }
  }
  cv::Mat panel;
  cv::hconcat(image_bgr, picture, panel);
  const auto& names = lut.class_names();
  const int row = 22;
  cv::Mat legend(row * (static_cast<int>(names.size()) + 1) + 6, panel.cols, CV_8UC3, cv::Scalar(40, 40, 40));
  const double total = std::max<double>(1.0, static_cast<double>(image_bgr.total()));
  auto line = [&](int i, const cv::Scalar& colour, const std::string& text) {
    const int top = 4 + i * row;
    cv::rectangle(legend, cv::Rect(6, top + 2, 16, 16), colour, cv::FILLED);
    cv::rectangle(legend, cv::Rect(6, top + 2, 16, 16), cv::Scalar(160, 160, 160), 1);
    cv::putText(legend, text, cv::Point(30, top + 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(235, 235, 235), 1,
                cv::LINE_AA);
  };
  auto share = [&](std::int64_t n) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f%%", 100.0 * static_cast<double>(n) / total);
    return std::string(text);
  };
  for (std::size_t k = 0; k < names.size(); ++k) {
    const bool shown = only < 0 || static_cast<std::size_t>(only) == k;
    line(static_cast<int>(k), shown ? class_colour(static_cast<int>(k)) : cv::Scalar(40, 40, 40),
         std::to_string(k) + " " + names[k] + (shown ? "  " + share(s.count[k]) : "  (not shown)"));
  }
  line(static_cast<int>(names.size()), cv::Scalar(0, 0, 0), "no class  " + share(s.none));
  cv::Mat out;
  cv::vconcat(panel, legend, out);
  return out;
}

// Cells holding both classes of each pair, for the pairs that share any.
struct Overlap {
  int a, b;
  std::int64_t cells;
};

inline std::vector<std::int64_t> class_cells(const parvis::Lut& lut) {
  std::vector<std::int64_t> n(lut.class_names().size(), 0);
  for (std::size_t i = 0; i < lut.cells(); ++i)
    for (std::size_t k = 0; k < n.size(); ++k)
      if (lut.data()[i] & (1u << k)) ++n[k];
  return n;
}

inline std::vector<Overlap> overlaps(const parvis::Lut& lut) {
  const int classes = static_cast<int>(lut.class_names().size());
  std::vector<std::int64_t> pair(64, 0);
  for (std::size_t i = 0; i < lut.cells(); ++i) {
    const std::uint8_t m = lut.data()[i];
    if (!(m & (m - 1))) continue;
    for (int a = 0; a < classes; ++a)
      for (int b = a + 1; b < classes; ++b)
        if ((m >> a & 1) && (m >> b & 1)) ++pair[static_cast<std::size_t>(a * 8 + b)];
  }
  std::vector<Overlap> out;
  for (int a = 0; a < classes; ++a)
    for (int b = a + 1; b < classes; ++b)
      if (pair[static_cast<std::size_t>(a * 8 + b)]) out.push_back({a, b, pair[static_cast<std::size_t>(a * 8 + b)]});
  return out;
}

}  // namespace parvis_lut
