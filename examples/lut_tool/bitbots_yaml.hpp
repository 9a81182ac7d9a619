#pragma once
// The Hamburg Bit-Bots colour-space YAML (`parvis_lut build --bitbots-yaml`): three equal-length
// integer lists `red`, `green`, `blue`, entry i of each giving one RGB colour of the class. Their
// vision (bitbots_vision, vision_modules/color.py) reads either the lists at the top level or, from
// their older colour picker, under `color_values:` and one set name (`greenField:`); the files they
// ship write each list as one flow sequence with a trailing comma. This reader takes those shapes,
// `color_space:` in place of `color_values:`, flow lists over several lines and block lists
// (`- 12` lines), and nothing else.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lut_tool/text_lines.hpp"

namespace parvis_lut {

using Rgb = std::array<std::uint8_t, 3>;

inline std::vector<Rgb> parse_bitbots_colours(const std::string& text, const std::string& source) {
  const std::vector<std::string> lines = split_lines(text);
  std::vector<int> lists[3];  // red, green, blue
  std::size_t list_line[3] = {0, 0, 0};
  int open = -1;              // the list that later lines add to
  bool open_is_flow = false;  // a '[' not yet closed
  std::size_t open_indent = 0;
  std::size_t container_indent = 0;
  bool has_container = false;
  std::string set_name;
  std::size_t set_indent = 0;

  auto add_items = [&](std::string items, std::size_t number) {
    // Items of a flow list; a trailing comma before ']' is allowed (their files have one).
    std::size_t start = 0;
    while (start < items.size()) {
      std::size_t comma = items.find(',', start);
      if (comma == std::string::npos) comma = items.size();
      const std::string item = trim(items.substr(start, comma - start));
      start = comma + 1;
      if (item.empty()) {
        if (comma == items.size()) break;
        fail_at(source, number, "an empty item in the list");
      }
      int value = 0;
      if (!parse_int(item, value) || value < 0 || value > 255)
        fail_at(source, number, "'" + item + "' is not a colour value 0..255");
      lists[open].push_back(value);
    }
  };
  auto flow_part = [&](const std::string& part, std::size_t number) {
    const std::size_t close = part.find(']');
    if (close == std::string::npos) {
      add_items(part, number);
      return;
    }
    if (!trim(part.substr(close + 1)).empty())
      fail_at(source, number, "text after the list's ']': '" + trim(part.substr(close + 1)) + "'");
    add_items(part.substr(0, close), number);
    open_is_flow = false;
    open = -1;
  };

  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t number = i + 1;
    const std::string line = strip_comment(lines[i]);
    if (trim(line).empty()) continue;
    if (open_is_flow) {
      flow_part(line, number);
      continue;
    }
    const std::size_t indent = indentation(line);
    const std::string rest = line.substr(indent);
    if (rest[0] == '-') {
      int value = 0;
      if (open < 0 || indent < open_indent) fail_at(source, number, "a list item outside the red, green or blue list");
      if (rest.size() < 2 || !is_blank(rest[1]) || !parse_int(rest.substr(1), value) || value < 0 || value > 255)
        fail_at(source, number, "expected '- <colour value 0..255>', got '" + rest + "'");
      lists[open].push_back(value);
      continue;
    }
    open = -1;
    const std::size_t colon = rest.find(':');
    if (colon == std::string::npos || colon == 0)
      fail_at(source, number, "expected 'key:' or 'red|green|blue: [...]', got '" + rest + "'");
    const std::string key = trim(rest.substr(0, colon));
    const std::string value = trim(rest.substr(colon + 1));
    const int channel = key == "red" ? 0 : key == "green" ? 1 : key == "blue" ? 2 : -1;
    if (channel >= 0) {
      if (list_line[channel])
        fail_at(source, number, "'" + key + "' again (first on line " + std::to_string(list_line[channel]) + ")");
      if (has_container && indent <= container_indent)
        fail_at(source, number, "'" + key + "' must be inside the colour set it follows");
      list_line[channel] = number;
      open = channel;
      open_indent = indent;
      if (value.empty()) continue;  // a block list follows
      if (value[0] != '[') fail_at(source, number, "'" + key + "' must be a list of integers, got '" + value + "'");
      open_is_flow = true;
      flow_part(value.substr(1), number);
      continue;
    }
    if (!value.empty()) fail_at(source, number, "unexpected key '" + key + "' (only red, green, blue lists)");
    if ((key == "color_values" || key == "color_space") && indent == 0 && !has_container) {
      has_container = true;
      container_indent = indent;
      continue;
    }
    if (has_container && set_name.empty() && indent > container_indent && !list_line[0] && !list_line[1] &&
        !list_line[2]) {
      set_name = key;
      set_indent = indent;
      container_indent = set_indent;  // the lists must be inside the set
      continue;
    }
    fail_at(source, number,
            "unexpected key '" + key + "'" +
                (set_name.empty() ? "" : " (the file holds the set '" + set_name + "'; one set per file)"));
  }
  if (open_is_flow) parvis::detail::throw_error(source + ": a list is not closed by ']'");
  static const char* const names[3] = {"red", "green", "blue"};
  for (int c = 0; c < 3; ++c)
    if (!list_line[c]) parvis::detail::throw_error(source + ": no '" + names[c] + "' list");
  if (lists[0].size() != lists[1].size() || lists[0].size() != lists[2].size())
    parvis::detail::throw_error(source + ": the lists differ in length (red " + std::to_string(lists[0].size()) +
                                ", green " + std::to_string(lists[1].size()) + ", blue " +
                                std::to_string(lists[2].size()) + ")");
  if (lists[0].empty()) parvis::detail::throw_error(source + ": the lists are empty");
  std::vector<Rgb> colours(lists[0].size());
  for (std::size_t k = 0; k < colours.size(); ++k)
    colours[k] = {static_cast<std::uint8_t>(lists[0][k]), static_cast<std::uint8_t>(lists[1][k]),
                  static_cast<std::uint8_t>(lists[2][k])};
  return colours;
}

inline std::vector<Rgb> read_bitbots_colours(const std::string& path) {
  return parse_bitbots_colours(read_text_file(path, "--bitbots-yaml"), path);
}

}  // namespace parvis_lut
