#pragma once
// The box files of `parvis_lut build --hsv / --yuv` (docs/tools/parvis_lut.md): a class name alone on
// a line ending in ':', then one `- [lo, hi, lo, hi, lo, hi]` line per box; `#` starts a comment
// anywhere. A reader of exactly this shape instead of cv::FileStorage, which hangs on some malformed
// texts and keeps an inline comment as part of the value.
#include <array>
#include <string>
#include <vector>

#include "lut_tool/text_lines.hpp"
#include "parvis/lut.hpp"

namespace parvis_lut {

enum class BoxSpace { hsv, yuv };

struct BoxClass {
  std::string name;
  std::vector<std::array<int, 6>> boxes;  // in the file's order: c0_lo c0_hi c1_lo c1_hi c2_lo c2_hi
  std::size_t line = 0;                   // of the name, for messages
};

namespace detail {

inline bool name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

inline void check_box(const std::array<int, 6>& b, BoxSpace space, const std::string& source, std::size_t line) {
  static const char* const hsv_fields[6] = {"h_lo", "h_hi", "s_lo", "s_hi", "v_lo", "v_hi"};
  static const char* const yuv_fields[6] = {"y_lo", "y_hi", "u_lo", "u_hi", "v_lo", "v_hi"};
  const char* const* fields = space == BoxSpace::hsv ? hsv_fields : yuv_fields;
  for (int k = 0; k < 6; ++k) {
    // OpenCV's 8-bit hue is degrees / 2.
    const int hi = space == BoxSpace::hsv && k < 2 ? 179 : 255;
    if (b[k] < 0 || b[k] > hi)
      fail_at(source, line,
              std::string(fields[k]) + " " + std::to_string(b[k]) + " is outside 0.." + std::to_string(hi));
  }
  // Only hue is circular: a low bound above the high one is a range through 0, elsewhere a mistake.
  for (int k = space == BoxSpace::hsv ? 2 : 0; k < 6; k += 2)
    if (b[k] > b[k + 1])
      fail_at(source, line,
              std::string(fields[k]) + " " + std::to_string(b[k]) + " is above " + fields[k + 1] + " " +
                  std::to_string(b[k + 1]) + (space == BoxSpace::hsv ? " (only hue may wrap)" : ""));
}

inline std::array<int, 6> parse_box(const std::string& rest, const std::string& source, std::size_t line) {
  const std::string shape = "expected '- [lo, hi, lo, hi, lo, hi]' (six integers)";
  if (rest.size() < 2 || rest[0] != '-' || !is_blank(rest[1])) fail_at(source, line, shape);
  const std::string list = trim(rest.substr(1));
  if (list.size() < 2 || list.front() != '[' || list.back() != ']')
    fail_at(source, line, shape + ", got '" + rest + "'");
  std::array<int, 6> box{};
  std::size_t count = 0, start = 1;
  const std::size_t close = list.size() - 1;
  while (start <= close) {
    std::size_t comma = list.find(',', start);
    if (comma == std::string::npos || comma > close) comma = close;
    const std::string item = list.substr(start, comma - start);
    int value = 0;
    if (!parse_int(item, value)) fail_at(source, line, "'" + trim(item) + "' is not an integer; " + shape);
    if (count == 6) fail_at(source, line, "more than six numbers; " + shape);
    box[count++] = value;
    start = comma + 1;
  }
  if (count != 6) fail_at(source, line, std::to_string(count) + " numbers; " + shape);
  return box;
}

}  // namespace detail

// `source` names the text in messages: "<source>:<line>: <problem>".
inline std::vector<BoxClass> parse_boxes(const std::string& text, const std::string& source, BoxSpace space) {
  std::vector<BoxClass> classes;
  auto close_class = [&] {
    if (!classes.empty() && classes.back().boxes.empty())
      fail_at(source, classes.back().line, "class '" + classes.back().name + "' has no boxes");
  };
  const std::vector<std::string> lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t number = i + 1;
    const std::string line = strip_comment(lines[i]);
    if (trim(line).empty()) continue;
    const std::size_t indent = indentation(line);
    const std::string rest = line.substr(indent);
    if (rest[0] == '-') {
      if (classes.empty()) fail_at(source, number, "a box before any class name");
      const std::array<int, 6> box = detail::parse_box(rest, source, number);
      detail::check_box(box, space, source, number);
      classes.back().boxes.push_back(box);
      continue;
    }
    if (indent != 0) fail_at(source, number, "a class name must start the line; got '" + rest + "'");
    if (rest.back() != ':' || rest.find(':') != rest.size() - 1)
      fail_at(source, number, "expected a class name followed by ':' alone on the line, got '" + rest + "'");
    const std::string name = trim(rest.substr(0, rest.size() - 1));
    if (name.empty()) fail_at(source, number, "an empty class name");
    for (char c : name)
      if (!detail::name_character(c))
        fail_at(source, number,
                "class name '" + name + "' holds '" + std::string(1, c) + "' (letters, digits, '_', '-' and '.' only)");
    if (name.size() > 64) fail_at(source, number, "class name '" + name + "' is longer than 64 bytes");
    for (const auto& c : classes)
      if (c.name == name)
        fail_at(source, number, "class '" + name + "' again (first on line " + std::to_string(c.line) + ")");
    close_class();
    classes.push_back({name, {}, number});
  }
  close_class();
  if (classes.empty()) parvis::detail::throw_error(source + ": no classes (expected 'name:' then '- [...]' lines)");
  return classes;
}

inline std::vector<BoxClass> read_boxes(const std::string& path, BoxSpace space) {
  return parse_boxes(read_text_file(path, space == BoxSpace::hsv ? "--hsv" : "--yuv"), path, space);
}

inline std::vector<parvis::HsvBox> hsv_boxes(const BoxClass& c) {
  std::vector<parvis::HsvBox> out;
  for (const auto& b : c.boxes) out.push_back({b[0], b[1], b[2], b[3], b[4], b[5]});
  return out;
}

inline std::vector<parvis::YuvBox> yuv_boxes(const BoxClass& c) {
  std::vector<parvis::YuvBox> out;
  for (const auto& b : c.boxes) out.push_back({b[0], b[1], b[2], b[3], b[4], b[5]});
  return out;
}

}  // namespace parvis_lut
