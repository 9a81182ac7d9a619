#pragma once
// Line handling shared by the small, strict readers of parvis_lut (box files, Bit-Bots colour
// spaces, YOLO labels, image lists): every problem is reported as "<file>:<line>: <problem>".
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "parvis/error.hpp"

namespace parvis_lut {

// Whole files are read at once; a cap keeps a wrong argument (a video, a device) from filling memory.
inline std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) parvis::detail::throw_error(what + ": cannot read '" + path + "'");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  constexpr std::streamoff limit = std::streamoff{256} << 20;
  if (size > limit)
    parvis::detail::throw_error(what + ": '" + path + "' is over 256 MiB, not a text file of this kind");
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The lines of a text, without their '\n' or a Windows '\r'.
inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    start = end + 1;
  }
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

inline std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && is_blank(s[a])) ++a;
  while (b > a && is_blank(s[b - 1])) --b;
  return s.substr(a, b - a);
}

// The line without a '#' comment and trailing blanks.
inline std::string strip_comment(const std::string& line) {
  const std::size_t hash = line.find('#');
  std::string kept = hash == std::string::npos ? line : line.substr(0, hash);
  while (!kept.empty() && is_blank(kept.back())) kept.pop_back();
  return kept;
}

inline std::size_t indentation(const std::string& line) {
  std::size_t n = 0;
  while (n < line.size() && is_blank(line[n])) ++n;
  return n;
}

[[noreturn]] inline void fail_at(const std::string& source, std::size_t line, const std::string& problem) {
  parvis::detail::throw_error(source + ":" + std::to_string(line) + ": " + problem);
}

// A decimal integer, optionally signed, and nothing else; false for anything else or for a value
// beyond +-999999 (every field of these files is a small number).
inline bool parse_int(const std::string& text, int& value) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  const std::size_t i = t[0] == '-' || t[0] == '+' ? 1 : 0;
  if (i == t.size() || t.size() - i > 6) return false;
  for (std::size_t k = i; k < t.size(); ++k)
    if (t[k] < '0' || t[k] > '9') return false;
  value = std::atoi(t.c_str());
  return true;
}

}  // namespace parvis_lut
