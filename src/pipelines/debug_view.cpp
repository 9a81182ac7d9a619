// Debug pictures (parvis/debug_view.hpp).
#include "parvis/debug_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "parvis/opencv.hpp"

namespace parvis {
namespace {

constexpr int tile_w = 512, picture_h = 424, title_h = 24, footer_h = 40;
constexpr int tile_h = title_h + picture_h + footer_h;
constexpr int font = cv::FONT_HERSHEY_SIMPLEX;
constexpr double footer_font = 0.4;
const cv::Scalar strip_colour(48, 48, 48), title_ink(255, 255, 255), picture_colour(30, 30, 30),
    footer_ink(220, 220, 220), ball_ink(0, 0, 255), robot_ink(0, 255, 0), tall_ink(255, 255, 0),
    robot_marker(255, 0, 255), fov_ink(170, 170, 170), axis_ink(200, 200, 200);

// The class colours by LUT bit: with the scene table (ball, field, line) bit order they read as
// the things themselves.
const cv::Vec3b class_colours[8] = {{0, 140, 255}, {0, 170, 0},   {255, 255, 255}, {0, 255, 255},
                                    {255, 0, 0},   {255, 0, 255}, {0, 0, 255},     {128, 128, 128}};
// Fig. 7 of the paper: green low, blue mid, yellow high.
const cv::Vec3b band_colours[3] = {{0, 200, 0}, {255, 80, 0}, {0, 230, 255}};

cv::Mat fetch(const Executor& ex, const Image& image) {
  cv::Mat out(image.height(), image.width(), cv_type_of(image.format()));
  ex.download(image, {out.data, out.cols, out.rows, out.step[0], image.format()});
  return out;
}

// A stable, distinct colour per label.
cv::Vec3b label_colour(std::int32_t label) {
  const auto h = static_cast<std::uint32_t>(label) * 2654435761u;
  return {static_cast<std::uint8_t>(64 + (h & 191)), static_cast<std::uint8_t>(64 + ((h >> 8) & 191)),
          static_cast<std::uint8_t>(64 + ((h >> 16) & 191))};
}

cv::Mat labels_picture(const cv::Mat& labels) {
  cv::Mat out(labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (const auto l = labels.at<std::int32_t>(y, x)) out.at<cv::Vec3b>(y, x) = label_colour(l);
  return out;
}

std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[96];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

// Text over a picture: an outline keeps it readable on any background.
void label(cv::Mat& picture, const std::string& text, cv::Point at, const cv::Scalar& ink, double size = 0.4) {
  cv::putText(picture, text, at, font, size, cv::Scalar(0, 0, 0), 3);
  cv::putText(picture, text, at, font, size, ink, 1);
}

// A tile: the title strip, the picture area and the footer (legend) strip. Drawing goes through
// the views, so nothing drawn for the picture can spill into the strips.
struct Tile {
  cv::Mat image, picture, footer;
};

Tile make_tile(const std::string& title) {
  Tile t;
  t.image = cv::Mat(tile_h, tile_w, CV_8UC3, strip_colour);
  t.picture = t.image(cv::Rect(0, title_h, tile_w, picture_h));
  t.picture.setTo(picture_colour);
  t.footer = t.image(cv::Rect(0, title_h + picture_h, tile_w, footer_h));
  // LINE_8: the strip holds exactly two colours.
  cv::putText(t.image, title, {8, 17}, font, 0.55, title_ink, 1, cv::LINE_8);
  return t;
}

void footer_text(Tile& t, int line, int x, const std::string& text, const cv::Scalar& ink = footer_ink) {
  cv::putText(t.footer, text, {x, 15 + 18 * line}, font, footer_font, ink, 1, cv::LINE_8);
}

// A colour square and its name on a footer line; returns where the next one starts.
int swatch(Tile& t, int line, int x, const cv::Vec3b& colour, const std::string& name) {
  const int y = 5 + 18 * line;
  cv::rectangle(t.footer, cv::Rect(x, y, 12, 12), cv::Scalar(colour[0], colour[1], colour[2]), cv::FILLED);
  cv::rectangle(t.footer, cv::Rect(x, y, 12, 12), cv::Scalar(110, 110, 110), 1);
  footer_text(t, line, x + 16, name);
  int baseline = 0;
  return x + 16 + cv::getTextSize(name, font, footer_font, 1, &baseline).width + 14;
}

// Where a source picture lands in a tile's picture area: scaled to fit, centred.
struct Placement {
  double scale = 1;
  cv::Point2d offset;
  cv::Point at(const Eigen::Vector2d& pixel) const {
    return {static_cast<int>(std::lround(offset.x + (pixel.x() + 0.5) * scale)),
            static_cast<int>(std::lround(offset.y + (pixel.y() + 0.5) * scale))};
  }
};

Placement place(const cv::Mat& picture, Tile& t) {
  cv::Mat bgr;
  if (picture.channels() == 1)
    cv::cvtColor(picture, bgr, cv::COLOR_GRAY2BGR);
  else
    bgr = picture;
  Placement p;
  p.scale = std::min(static_cast<double>(tile_w) / bgr.cols, static_cast<double>(picture_h) / bgr.rows);
  const cv::Size size(std::clamp(static_cast<int>(std::lround(bgr.cols * p.scale)), 1, tile_w),
                      std::clamp(static_cast<int>(std::lround(bgr.rows * p.scale)), 1, picture_h));
  cv::Mat scaled;
  cv::resize(bgr, scaled, size, 0, 0, p.scale >= 1 ? cv::INTER_NEAREST : cv::INTER_AREA);
  const int x = (tile_w - size.width) / 2, y = (picture_h - size.height) / 2;
  scaled.copyTo(t.picture(cv::Rect(x, y, size.width, size.height)));
  p.offset = {static_cast<double>(x), static_cast<double>(y)};
  p.scale = static_cast<double>(size.width) / bgr.cols;
  return p;
}

void mark_balls(Tile& t, const Placement& p, const Detections& detections, bool with_range) {
  for (const auto& b : detections.balls) {
    const cv::Point c = p.at(b.pixel);
    const int r = std::max(6, static_cast<int>(std::sqrt(static_cast<double>(b.pixels) / CV_PI) * p.scale) + 3);
    cv::circle(t.picture, c, r, ball_ink, 2);
    if (with_range)
      label(t.picture, format("%.2f m", b.robot.norm() / 1000.0) + (b.in_air ? " air" : ""), {c.x + r + 3, c.y + 4},
            cv::Scalar(255, 255, 255), 0.45);
  }
}

// A ground grid in a map tile: margins on the left and below for the axes.
constexpr int axis_left = 36, axis_bottom = 18, axis_top = 16, axis_right = 6;

struct MapGeometry {
  const GroundGrid* grid = nullptr;
  double scale = 1;
  cv::Point origin;  // the grid's top-left corner in the picture area
  cv::Size size;     // the grid's size in the picture area
  cv::Point2d at(const Eigen::Vector2f& p) const {
    return {origin.x + (grid->y_max - p.y()) / grid->cell * scale,
            origin.y + (grid->x_max - p.x()) / grid->cell * scale};
  }
  double pixels_per_mm() const { return scale / grid->cell; }
};

MapGeometry map_geometry(const GroundGrid& grid) {
  MapGeometry g;
  g.grid = &grid;
  const int w = tile_w - axis_left - axis_right, h = picture_h - axis_top - axis_bottom;
  g.scale = std::min(static_cast<double>(w) / grid.cols, static_cast<double>(h) / grid.rows);
  g.size = {std::max(1, static_cast<int>(grid.cols * g.scale)), std::max(1, static_cast<int>(grid.rows * g.scale))};
  g.origin = {axis_left + (w - g.size.width) / 2, axis_top + (h - g.size.height) / 2};
  return g;
}

// Tick spacing in metres: the smallest step at least 36 picture pixels apart.
double tick_step(const MapGeometry& g) {
  for (const double step : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0})
    if (step * 1000.0 * g.pixels_per_mm() >= 36) return step;
  return 1000.0;
}

void draw_axes(Tile& t, const MapGeometry& g) {
  const GroundGrid& grid = *g.grid;
  const double step = tick_step(g);
  const int left = g.origin.x - 3, bottom = g.origin.y + g.size.height + 2;
  cv::arrowedLine(t.picture, {left, bottom}, {left, g.origin.y - 6}, axis_ink, 1, cv::LINE_8, 0, 6.0 / g.size.height);
  cv::arrowedLine(t.picture, {left, bottom}, {g.origin.x - 10, bottom}, axis_ink, 1, cv::LINE_8, 0, 0.5);
  cv::line(t.picture, {left, bottom}, {g.origin.x + g.size.width, bottom}, axis_ink, 1);
  const double x_min = grid.x_max - grid.rows * grid.cell, y_min = grid.y_max - grid.cols * grid.cell;
  for (double m = std::ceil(x_min / 1000.0 / step) * step; m * 1000.0 <= grid.x_max + 1e-3; m += step) {
    const int y = static_cast<int>(std::lround(g.at({static_cast<float>(m * 1000.0), 0}).y));
    cv::line(t.picture, {left - 4, y}, {left, y}, axis_ink, 1);
    const std::string text = format("%g", m);
    int baseline = 0;
    const int w = cv::getTextSize(text, font, 0.35, 1, &baseline).width;
    cv::putText(t.picture, text, {left - 6 - w, y + 4}, font, 0.35, axis_ink, 1);
  }
  for (double m = std::ceil(y_min / 1000.0 / step) * step; m * 1000.0 <= grid.y_max + 1e-3; m += step) {
    const int x = static_cast<int>(std::lround(g.at({0, static_cast<float>(m * 1000.0)}).x));
    cv::line(t.picture, {x, bottom}, {x, bottom + 4}, axis_ink, 1);
    const std::string text = format("%g", m);
    int baseline = 0;
    const int w = cv::getTextSize(text, font, 0.35, 1, &baseline).width;
    cv::putText(t.picture, text, {x - w / 2, bottom + 14}, font, 0.35, axis_ink, 1);
  }
  cv::putText(t.picture, "x fwd (m)", {2, 11}, font, 0.35, axis_ink, 1);
  cv::putText(t.picture, "y left", {2, picture_h - 3}, font, 0.35, axis_ink, 1);
}

// The robot (a triangle from the robot-frame origin along +x) and the depth camera's horizontal
// field of view (its optical-centre row's edge rays on the ground plane).
void draw_robot(Tile& t, const MapGeometry& g, const Perception& perception) {
  cv::Mat area = t.picture(cv::Rect(g.origin, g.size));
  const cv::Point2d shift(-g.origin.x, -g.origin.y);
  const PinholeCamera& camera = perception.registration().model().depth_camera();
  const Eigen::Isometry3f& pose = perception.pose();
  const Eigen::Vector2f eye = pose.translation().head<2>();
  const float sign = perception.obstacle_detector().config().mirrored_cloud ? -1.0f : 1.0f;
  const float reach = 4.0f * std::max(g.grid->x_max, g.grid->y_max) + 1e4f;
  for (const float u : {(0.0f - camera.cx) / camera.fx, (static_cast<float>(camera.width) - camera.cx) / camera.fx}) {
    const Eigen::Vector3f ray = pose.linear() * Eigen::Vector3f(sign * u, 0.0f, 1.0f);
    const Eigen::Vector2f ground = ray.head<2>();
    if (ground.norm() < 1e-3f) continue;  // looking straight down: no edge on the ground
    const Eigen::Vector2f far = eye + ground.normalized() * reach;
    cv::line(area, g.at(eye) + shift, g.at(far) + shift, fov_ink, 1, cv::LINE_AA);
  }
  const cv::Point2d o = g.at({0, 0}) + shift;
  const std::vector<cv::Point> triangle{{static_cast<int>(o.x), static_cast<int>(o.y) - 16},
                                        {static_cast<int>(o.x) - 7, static_cast<int>(o.y)},
                                        {static_cast<int>(o.x) + 7, static_cast<int>(o.y)}};
  cv::fillConvexPoly(area, triangle, robot_marker);
  cv::polylines(area, triangle, true, cv::Scalar(255, 255, 255), 1);
}

// A 1 m bar at the right of footer line 1 (longer when 1 m is too short to see).
void scale_bar(Tile& t, const MapGeometry& g) {
  double metres = 1;
  while (metres * 1000.0 * g.pixels_per_mm() < 12 && metres < 1e5) metres *= 10;
  const int length = std::max(1, static_cast<int>(std::lround(metres * 1000.0 * g.pixels_per_mm())));
  const int right = tile_w - 10, left = std::max(tile_w / 2, right - length), y = 5 + 18 + 8;
  cv::line(t.footer, {left, y}, {right, y}, footer_ink, 2);
  cv::line(t.footer, {left, y - 4}, {left, y + 4}, footer_ink, 1);
  cv::line(t.footer, {right, y - 4}, {right, y + 4}, footer_ink, 1);
  const std::string text = format("%g m", metres);
  int baseline = 0;
  footer_text(t, 1, left - 6 - cv::getTextSize(text, font, footer_font, 1, &baseline).width, text);
}

Tile map_tile(const std::string& title, const cv::Mat& grid_picture, const MapGeometry& g,
              const Perception& perception) {
  Tile t = make_tile(title);
  cv::Mat scaled;
  cv::resize(grid_picture, scaled, g.size, 0, 0, cv::INTER_NEAREST);
  scaled.copyTo(t.picture(cv::Rect(g.origin, g.size)));
  draw_axes(t, g);
  draw_robot(t, g, perception);
  scale_bar(t, g);
  return t;
}

std::string band_range(const GroundGrid& grid, int k) {
  return format("%.0f-%.0f mm", grid.band_edges[static_cast<std::size_t>(k)],
                grid.band_edges[static_cast<std::size_t>(k) + 1]);
}

}  // namespace

cv::Mat debug_panel(const Perception& perception, const Detections& detections) {
  const Executor& ex = perception.executor();
  const RegistrationPlan& reg = perception.registration();
  const BallDetector& ball = perception.ball_detector();
  const ObstacleDetector& obstacles = perception.obstacle_detector();
  const GroundGrid& grid = obstacles.config().grid;

  // Registered colour with the balls.
  cv::Mat colour = fetch(ex, reg.registered_colour());
  if (colour.channels() == 4) cv::cvtColor(colour, colour, cv::COLOR_BGRA2BGR);
  if (reg.options().colour_format == PixelFormat::rgb8) cv::cvtColor(colour, colour, cv::COLOR_RGB2BGR);
  Tile colour_tile = make_tile("registered colour + balls");
  mark_balls(colour_tile, place(colour, colour_tile), detections, true);
  swatch(colour_tile, 0, 8, {0, 0, 255}, "ball: distance from the robot (m), air = in the air");
  footer_text(colour_tile, 1, 8, "colour registered to the depth image; black: no depth");

  // LUT classes: a pixel shows its lowest class bit.
  const cv::Mat classes = fetch(ex, reg.class_mask());
  cv::Mat segmentation(classes.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < classes.rows; ++y)
    for (int x = 0; x < classes.cols; ++x)
      for (int k = 0; k < 8; ++k)
        if (classes.at<std::uint8_t>(y, x) & (1 << k)) {
          segmentation.at<cv::Vec3b>(y, x) = class_colours[k];
          break;
        }
  Tile lut_tile = make_tile("LUT segmentation");
  place(segmentation, lut_tile);
  {
    const auto& names = perception.lut().class_names();
    int line = 0, x = 8;
    auto add = [&](const cv::Vec3b& swatch_colour, const std::string& name) {
      int baseline = 0;
      if (x > 8 && x + 16 + cv::getTextSize(name, font, footer_font, 1, &baseline).width > tile_w) line = 1, x = 8;
      x = swatch(lut_tile, line, x, swatch_colour, name);
    };
    for (std::size_t k = 0; k < names.size() && k < 8; ++k) add(class_colours[k], names[k]);
    add({0, 0, 0}, "no class");
  }

  const bool morphology = !ball.config().morphology.empty();
  Tile mask_tile = make_tile(morphology ? "ball mask after morphology" : "ball mask (no morphology)");
  place(fetch(ex, morphology ? ball.morphed() : ball.selected()), mask_tile);
  swatch(mask_tile, 0, 8, {255, 255, 255}, "ball-colour pixels");
  footer_text(mask_tile, 1, 8, "from the ball classes of the LUT");

  Tile labels_tile = make_tile("ball components + detected balls");
  mark_balls(labels_tile, place(labels_picture(fetch(ex, ball.labels())), labels_tile), detections, false);
  footer_text(labels_tile, 0, 8, "a colour per connected component of the mask");
  swatch(labels_tile, 1, 8, {0, 0, 255}, "detected ball");

  // Fig. 7 colours: a cell shows the highest band that has points.
  const MapGeometry g = map_geometry(grid);
  const auto& bands = obstacles.bands();
  std::vector<cv::Mat> counts;
  for (const auto& b : bands) counts.push_back(fetch(ex, b));
  const int shown_bands = std::min(3, static_cast<int>(counts.size()));
  cv::Mat histogram(grid.rows, grid.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < grid.cols; ++x)
      for (int k = shown_bands - 1; k >= 0; --k)
        if (counts[static_cast<std::size_t>(k)].at<std::int32_t>(y, x) != 0) {
          histogram.at<cv::Vec3b>(y, x) = band_colours[k];
          break;
        }
  Tile band_tile = map_tile("height bands (Fig. 7), top view", histogram, g, perception);
  {
    static const char* band_names[3] = {"low ", "mid ", "high "};
    int x = 8;
    for (int k = 0; k < shown_bands; ++k)
      x = swatch(band_tile, 0, x, band_colours[k], band_names[k] + band_range(grid, k));
    footer_text(band_tile, 1, 8, "a cell: its highest band; magenta: robot; grey: view");
  }

  cv::Mat object_map = fetch(ex, obstacles.object_map()) * 255;
  cv::cvtColor(object_map, object_map, cv::COLOR_GRAY2BGR);
  Tile object_tile = map_tile("object map, top view", object_map, g, perception);
  swatch(object_tile, 0, 8, {255, 255, 255}, "object cell (robot or tall-obstacle class)");
  footer_text(object_tile, 1, 8, "magenta: robot; grey: the camera's view");

  // Inferno over [0, 0.5] of a full cell: the threshold sits inside the range.
  constexpr double filtered_top = 0.5;
  cv::Mat filtered8;
  fetch(ex, obstacles.filtered()).convertTo(filtered8, CV_8U, 255.0 / filtered_top);
  cv::applyColorMap(filtered8, filtered8, cv::COLORMAP_INFERNO);
  Tile filtered_tile = map_tile("Gaussian-filtered map + obstacles", filtered8, g, perception);
  for (const auto& o : detections.obstacles) {
    const cv::Point2d c = g.at(o.position);
    const bool robot = o.kind == ObstacleKind::robot;
    cv::drawMarker(filtered_tile.picture, c, robot ? robot_ink : tall_ink,
                   robot ? cv::MARKER_CROSS : cv::MARKER_TILTED_CROSS, 16, 2);
    label(filtered_tile.picture, std::string(to_string(o.kind)) + format(" %.2f m", o.position.norm() / 1000.0),
          {static_cast<int>(c.x) + 10, static_cast<int>(c.y) - 6}, robot ? robot_ink : tall_ink);
  }
  for (const auto& b : detections.balls) {
    const cv::Point2d c = g.at(b.robot.head<2>());
    cv::circle(filtered_tile.picture, c, 6, ball_ink, 2);
    label(filtered_tile.picture, format("ball %.2f m", b.robot.norm() / 1000.0),
          {static_cast<int>(c.x) + 9, static_cast<int>(c.y) + 4}, cv::Scalar(80, 80, 255));
  }
  {
    cv::Mat ramp(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::applyColorMap(ramp, ramp, cv::COLORMAP_INFERNO);
    const int left = 8, width = 160;
    cv::Mat bar;
    cv::resize(ramp, bar, {width, 10}, 0, 0, cv::INTER_LINEAR);
    footer_text(filtered_tile, 0, left, "0");
    bar.copyTo(filtered_tile.footer(cv::Rect(left + 12, 6, width, 10)));
    const int tx = left + 12 + static_cast<int>(std::lround(obstacles.config().threshold / filtered_top * width));
    if (tx <= left + 12 + width) cv::line(filtered_tile.footer, {tx, 3}, {tx, 18}, footer_ink, 1);
    footer_text(filtered_tile, 0, left + 16 + width,
                format("%.1f of a full cell; tick: threshold %.2f", filtered_top, obstacles.config().threshold));
    int x = swatch(filtered_tile, 1, 8, {0, 255, 0}, "robot");
    x = swatch(filtered_tile, 1, x, {255, 255, 0}, "tall obstacle");
    swatch(filtered_tile, 1, x, {0, 0, 255}, "ball");
  }

  Tile legend = make_tile("detections (robot frame)");
  {
    int line = 18;
    const int last = picture_h - 8;
    auto say = [&](const std::string& text, const cv::Scalar& ink) {
      if (line > last) return;
      cv::putText(legend.picture, text, {10, line}, font, 0.45, ink, 1, cv::LINE_AA);
      line += 20;
    };
    say(std::to_string(detections.balls.size()) + " balls, " + std::to_string(detections.obstacles.size()) +
            " obstacles; distance from the robot",
        title_ink);
    for (const auto& b : detections.balls)
      say(format("ball %.2f m at (%.0f, %.0f, ", b.robot.norm() / 1000.0, b.robot.x(), b.robot.y()) +
              format("%.0f) mm, score %.2f", b.robot.z(), b.score) + (b.in_air ? ", in the air" : ""),
          cv::Scalar(80, 80, 255));
    for (const auto& o : detections.obstacles)
      say(std::string(to_string(o.kind)) +
              format(" %.2f m at (%.0f, %.0f) mm", o.position.norm() / 1000.0, o.position.x(), o.position.y()) + ", " +
              std::to_string(o.points) + " points",
          o.kind == ObstacleKind::robot ? robot_ink : tall_ink);
  }
  {
    double total = 0;
    for (const auto& s : detections.stages) total += s.milliseconds;
    footer_text(legend, 0, 8, "backend: " + ex.description().substr(0, 60));
    footer_text(legend, 1, 8,
                detections.stages.empty()
                    ? std::string("stage timings off (config profile)")
                    : std::to_string(detections.stages.size()) + format(" launches, %.2f ms in total", total));
  }

  cv::Mat top, bottom, panel;
  cv::hconcat(std::vector<cv::Mat>{colour_tile.image, lut_tile.image, mask_tile.image, labels_tile.image}, top);
  cv::hconcat(std::vector<cv::Mat>{band_tile.image, object_tile.image, filtered_tile.image, legend.image}, bottom);
  cv::vconcat(top, bottom, panel);
  return panel;
}

}  // namespace parvis
