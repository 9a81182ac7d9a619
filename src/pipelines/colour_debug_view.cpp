#include "parvis/colour_debug_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "parvis/error.hpp"

namespace parvis {

namespace {

constexpr int font = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar strip_colour(48, 48, 48), title_ink(255, 255, 255), legend_ink(220, 220, 220);
const cv::Vec3b ball_colour{0, 140, 255}, line_colour{255, 255, 255}, field_colour{40, 160, 40},
    dark_colour{200, 60, 20};

// Strips and text grow with the frame, so that a 1920-wide picture shown at screen size reads
// like a 640-wide one.
struct Layout {
  int k, title_h, legend_h;
  double text;
  explicit Layout(int width) : k(std::max(1, width / 640)), title_h(24 * k), legend_h(60 * k), text(0.45 * k) {}
  int baseline(int line) const { return 16 * k + 18 * k * line; }
};

std::uint8_t class_bit(const Lut& lut, const std::string& name) {
  const auto& names = lut.class_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!name.empty() && names[i] == name) return static_cast<std::uint8_t>(1u << i);
  return 0;
}

void segmentation_picture(const ColourDetector& detector, cv::Mat& out) {
  cv::Mat classes(detector.height(), detector.width(), CV_8UC1);
  detector.executor().download(detector.class_mask(),
                               {classes.data, classes.cols, classes.rows, classes.step[0], PixelFormat::u8});
  const ColourClasses& names = detector.config().classes;
  const Lut& lut = detector.lut();
  const std::uint8_t field = class_bit(lut, names.field), line = class_bit(lut, names.line),
                     dark = class_bit(lut, names.dark), ball = class_bit(lut, names.ball);
  out.setTo(cv::Scalar(0, 0, 0));
  for (int y = 0; y < classes.rows; ++y)
    for (int x = 0; x < classes.cols; ++x) {
      const std::uint8_t c = classes.at<std::uint8_t>(y, x);
      cv::Vec3b& p = out.at<cv::Vec3b>(y, x);
      if (c & ball)
        p = ball_colour;
      else if (c & line)
        p = line_colour;
      else if (c & field)
        p = field_colour;
      else if (c & dark)
        p = dark_colour;
    }
}

void label(cv::Mat& picture, const std::string& text, cv::Point at, const cv::Scalar& ink, const Layout& l) {
  const double size = 0.4 * l.k;
  cv::putText(picture, text, at, font, size, cv::Scalar(0, 0, 0), 3 * l.k);
  cv::putText(picture, text, at, font, size, ink, l.k);
}

// Strip text: LINE_8, so that a strip holds its background and its ink only.
void strip_text(cv::Mat& strip, const std::string& text, int x, int line, const Layout& l,
                const cv::Scalar& ink = legend_ink) {
  cv::putText(strip, text, {x, l.baseline(line)}, font, l.text, ink, l.k, cv::LINE_8);
}

// Colour squares with their names, left to right, wrapping to the strip's next line.
struct Legend {
  cv::Mat strip;
  const Layout& l;
  int x, line = 0;
  Legend(cv::Mat s, const Layout& layout) : strip(std::move(s)), l(layout), x(8 * layout.k) {}
  void add(const cv::Vec3b& colour, const std::string& name) {
    const int side = 12 * l.k;
    int baseline = 0;
    const int width = side + 4 * l.k + cv::getTextSize(name, font, l.text, l.k, &baseline).width;
    if (x > 8 * l.k && x + width > strip.cols) x = 8 * l.k, ++line;
    const cv::Rect box(x, l.baseline(line) - side + l.k, side, side);
    cv::rectangle(strip, box, cv::Scalar(colour[0], colour[1], colour[2]), cv::FILLED);
    cv::rectangle(strip, box, cv::Scalar(110, 110, 110), 1);
    strip_text(strip, name, x + side + 4 * l.k, line, l);
    x += width + 14 * l.k;
  }
};

std::string score_text(float score) {
  char text[16];
  std::snprintf(text, sizeof text, "%.2f", score);
  return text;
}

cv::Rect rect_of(const PixelBox& b) { return {b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0}; }

void draw_detections(cv::Mat& left, const ColourDetector& detector, const ColourDetections& detections,
                     const Layout& l) {
  const FieldBoundary& b = detector.boundary();
  for (std::size_t k = 0; k < b.points.size(); ++k)
    if (b.points[k] < detector.height())
      cv::circle(left, {b.first_column + static_cast<int>(k) * b.column_step, b.points[k]}, 2 * l.k,
                 cv::Scalar(255, 255, 0), cv::FILLED);
  std::vector<cv::Point> hull;
  for (std::size_t x = 0; x < b.hull.size(); ++x)
    if (b.hull[x] < detector.height()) hull.emplace_back(static_cast<int>(x), b.hull[x]);
  if (hull.size() >= 2) cv::polylines(left, hull, false, cv::Scalar(0, 255, 255), 2 * l.k);
  for (const auto& c : detections.balls) {
    if (c.accepted) continue;
    cv::rectangle(left, rect_of(c.box), cv::Scalar(150, 150, 150), l.k);
    if (c.score > 0.1f) label(left, score_text(c.score), {c.box.x0, c.box.y0 - 2 * l.k}, cv::Scalar(200, 200, 200), l);
  }
  for (const auto& o : detections.obstacles) {
    if (!o.candidate.accepted) continue;
    const cv::Scalar ink =
        o.kind == ColourObstacleKind::boundary_dent ? cv::Scalar(255, 0, 255) : cv::Scalar(0, 0, 255);
    cv::rectangle(left, rect_of(o.candidate.box), ink, 2 * l.k);
    label(left, score_text(o.candidate.score), {o.candidate.box.x0, o.candidate.box.y1 + 12 * l.k}, ink, l);
  }
  for (const auto& c : detections.balls) {
    if (!c.accepted) continue;
    cv::rectangle(left, rect_of(c.box), cv::Scalar(0, 255, 0), 2 * l.k);
    std::string text = "ball " + score_text(c.score);
    if (std::isfinite(c.ground.x()) && std::isfinite(c.ground.y())) {
      char distance[32];
      std::snprintf(distance, sizeof distance, " %.2f m", c.ground.norm() / 1000.0);
      text += distance;
    }
    // Above the box, or below it when the box touches the top.
    const int y = c.box.y0 >= 14 * l.k ? c.box.y0 - 4 * l.k : c.box.y1 + 14 * l.k;
    label(left, text, {c.box.x0, y}, cv::Scalar(0, 255, 0), l);
  }
}

}  // namespace

cv::Mat colour_debug_picture(const cv::Mat& frame, const ColourDetector& detector, const ColourDetections& detections) {
  const char* fn = "colour_debug_picture";
  detail::require(frame.type() == CV_8UC3 && frame.cols == detector.width() && frame.rows == detector.height(), fn,
                  "frame", "must be the 8-bit 3-channel frame the detector saw");
  const int w = frame.cols, h = frame.rows;
  const Layout l(w);
  cv::Mat out(l.title_h + h + l.legend_h, 2 * w, CV_8UC3, strip_colour);
  cv::Mat left = out(cv::Rect(0, l.title_h, w, h)), right = out(cv::Rect(w, l.title_h, w, h));
  frame.copyTo(left);
  draw_detections(left, detector, detections, l);
  segmentation_picture(detector, right);

  cv::Mat title = out(cv::Rect(0, 0, 2 * w, l.title_h));
  strip_text(title, "frame + detections", 8 * l.k, 0, l, title_ink);
  strip_text(title, "LUT classes (false colour)", w + 8 * l.k, 0, l, title_ink);

  cv::Mat legend_left = out(cv::Rect(0, l.title_h + h, w, l.legend_h)),
          legend_right = out(cv::Rect(w, l.title_h + h, w, l.legend_h));
  Legend left_legend(out(cv::Rect(0, l.title_h + h, w, l.legend_h)), l);
  left_legend.add({255, 255, 0}, "boundary points");
  left_legend.add({0, 255, 255}, "hull");
  left_legend.add({0, 255, 0}, "ball: score, ground m (" + std::to_string(detections.accepted_balls) + ")");
  left_legend.add({150, 150, 150}, "candidate (" + std::to_string(detections.balls.size()) + ")");
  const int dents = static_cast<int>(std::count_if(
      detections.obstacles.begin(), detections.obstacles.end(),
      [](const ColourObstacle& o) { return o.candidate.accepted && o.kind == ColourObstacleKind::boundary_dent; }));
  left_legend.add({0, 0, 255}, "obstacle (" + std::to_string(detections.accepted_obstacles - dents) + ")");
  left_legend.add({255, 0, 255}, "boundary dent (" + std::to_string(dents) + ")");

  const ColourClasses& names = detector.config().classes;
  const Lut& lut = detector.lut();
  Legend right_legend(out(cv::Rect(w, l.title_h + h, w, l.legend_h)), l);
  const std::pair<const std::string*, cv::Vec3b> classes[4] = {
      {&names.ball, ball_colour}, {&names.line, line_colour}, {&names.field, field_colour}, {&names.dark, dark_colour}};
  for (const auto& entry : classes)
    if (class_bit(lut, *entry.first))  // a class the table lacks is never drawn
      right_legend.add(entry.second, *entry.first + (entry.first == &names.dark ? " (robot colour)" : ""));
  right_legend.add({0, 0, 0}, "unclassified");
  return out;
}

}  // namespace parvis
