#pragma once
// Darknet/YOLO labelled images for `parvis_lut build --yolo`: a list file of image paths (relative
// ones from the list's folder), each image's `<same name>.txt` beside it with one
// `class x_centre y_centre width height` line per object, normalised to the image.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "lut_tool/text_lines.hpp"

namespace parvis_lut {

struct YoloBox {
  int id = 0;
  double xc = 0, yc = 0, w = 0, h = 0;
};

// The pixel columns [x0, x1) and rows [y0, y1) whose centres lie inside a box, clipped to the image.
struct PixelRect {
  int x0, y0, x1, y1;
};

inline PixelRect pixel_rect(const YoloBox& b, int width, int height) {
  // A pixel is inside when its centre is: lo <= x + 0.5 < hi.
  auto first = [](double lo, int size) {
    const double v = std::ceil(lo - 0.5);  // NaN when a huge box gives inf - inf: no pixels
    return !(v >= 0) ? 0 : v > size ? size : static_cast<int>(v);
  };
  const double x_lo = (b.xc - b.w / 2) * width, y_lo = (b.yc - b.h / 2) * height;
  return {first(x_lo, width), first(y_lo, height), first(x_lo + b.w * width, width),
          first(y_lo + b.h * height, height)};
}

inline bool parse_double(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

inline std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !is_blank(line[j])) ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

inline std::vector<YoloBox> parse_yolo_labels(const std::string& text, const std::string& source) {
  std::vector<YoloBox> boxes;
  const std::vector<std::string> lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string> words = split_words(lines[i]);
    if (words.empty()) continue;
    YoloBox b;
    if (words.size() != 5 || !parse_int(words[0], b.id) || b.id < 0 || !parse_double(words[1], b.xc) ||
        !parse_double(words[2], b.yc) || !parse_double(words[3], b.w) || !parse_double(words[4], b.h) || b.w < 0 ||
        b.h < 0)
      fail_at(source, i + 1,
              "expected 'class x_centre y_centre width height' (class >= 0, sizes >= 0), got '" + trim(lines[i]) + "'");
    boxes.push_back(b);
  }
  return boxes;
}

// Image paths of a list file, blank lines and '#' lines skipped.
inline std::vector<std::string> read_image_list(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::vector<std::string> images;
  for (const std::string& line : split_lines(read_text_file(path, "--yolo"))) {
    const std::string entry = trim(line);
    if (entry.empty() || entry[0] == '#') continue;
    const std::filesystem::path p(entry);
    images.push_back(p.is_absolute() ? p.string() : (folder / p).string());
  }
  if (images.empty()) parvis::detail::throw_error("--yolo: '" + path + "' lists no images");
  return images;
}

inline std::string label_path(const std::string& image) {
  return std::filesystem::path(image).replace_extension(".txt").string();
}

// obj.names: line k names class id k.
inline std::vector<std::string> read_names(const std::string& path) {
  std::vector<std::string> names;
  for (const std::string& line : split_lines(read_text_file(path, "--names"))) names.push_back(trim(line));
  while (!names.empty() && names.back().empty()) names.pop_back();
  if (names.empty()) parvis::detail::throw_error("--names: '" + path + "' names no classes");
  return names;
}

}  // namespace parvis_lut
