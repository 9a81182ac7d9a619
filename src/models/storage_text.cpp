// Why these checks: OpenCV 4.x's YAML reader (YAMLParser::parse, seen in 4.6.0) steps three bytes
// past the end of every document, assuming a "..." or "---" marker, and then waits for the next
// "---". When the text there starts with a single '-' instead, its loop neither advances nor fails,
// and cv::FileStorage::open never returns. A document ends early when a line is indented less than
// the top-level mapping, at a "..." line, or after a top-level flow collection or tagged value.
// parvis's files are one block mapping each, so refusing everything else is no loss and leaves no
// path into that loop. The other checks refuse what OpenCV would drop without a word: everything
// after a NUL byte, and the rest of a line after a lone carriage return. Base64 blocks (!!binary),
// which no parvis file holds, are refused too: OpenCV's reader of them also failed to return.
#include "models/storage_text.hpp"

#include <cctype>
#include <exception>
#include <string_view>

#include "parvis/error.hpp"

namespace parvis::detail {
namespace {

constexpr std::string_view kYamlDirective = "%YAML";

std::size_t leading_spaces(std::string_view line) {
  std::size_t n = 0;
  while (n < line.size() && line[n] == ' ') ++n;
  return n;
}

bool blank_or_comment(std::string_view line) {
  const std::size_t first = leading_spaces(line);
  return first == line.size() || line[first] == '#';
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// A tag naming OpenCV's base64 type in any of the spellings its reader takes (!!binary, !^binary,
// !<tag:yaml.org,2002:binary>). That reader has loops of its own that did not return on fuzzed rows.
bool binary_tag(std::string_view line) {
  for (std::size_t bang = line.find('!'); bang != std::string_view::npos; bang = line.find('!', bang + 1)) {
    const std::string_view tag = line.substr(bang, line.find(' ', bang) - bang);  // to the line's end if no space
    if (tag.find("binary") != std::string_view::npos) return true;
  }
  return false;
}

class YamlLines {
 public:
  YamlLines(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  void check() {
    enum class Phase { preamble, mapping, ended } phase = Phase::preamble;
    bool seen_start = false;
    std::size_t root_indent = 0, root_line = 0;
    for (std::size_t begin = 0; begin < text_.size();) {
      std::size_t end = text_.find('\n', begin);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(begin, end - begin);
      begin = end + 1;
      ++number_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.find('\r') != std::string_view::npos)
        fail("holds a carriage return that does not end the line (OpenCV would drop the rest of the line)");
      if (blank_or_comment(line)) continue;
      if (binary_tag(line)) fail("holds base64 data (a !!binary tag), which parvis does not read");
      const std::size_t indent = leading_spaces(line);
      const std::string_view content = line.substr(indent);
      switch (phase) {
        case Phase::preamble:
          // OpenCV reads '%' lines as directives only before the "---".
          if (content.front() == '%' && !seen_start) continue;
          if (starts_with(content, "---")) {
            if (!blank_or_comment(content.substr(3))) fail("'---' must stand alone on its line");
            if (seen_start) fail("has a second '---' before any key");
            seen_start = true;
            continue;
          }
          if (!(std::isalnum(static_cast<unsigned char>(content.front())) || content.front() == '_'))
            fail(std::string("starts with '") + content.front() +
                 "': the top level must be a block mapping of 'key: value' lines");
          phase = Phase::mapping;
          root_indent = indent;
          root_line = number_;
          break;
        case Phase::mapping:
          if (indent < root_indent)
            fail("is indented less than the first key (line " + std::to_string(root_line) +
                 "); the text must hold one top-level mapping");
          if (indent == root_indent && starts_with(content, "---"))
            fail("starts a second YAML document, which parvis does not read");
          if (indent == root_indent && starts_with(content, "...")) {
            if (!blank_or_comment(content.substr(3))) fail("'...' must stand alone on its line");
            phase = Phase::ended;
          }
          break;
        case Phase::ended:
          fail("follows the document end '...'");
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw_error(source_ + ": line " + std::to_string(number_) + " " + problem);
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t number_ = 0;
};

}  // namespace

std::string strip_yaml_comments(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    const bool has_newline = end != std::string::npos;
    if (!has_newline) end = text.size();
    const std::string_view line(text.data() + begin, end - begin);
    char quote = 0;
    std::size_t keep = line.size();
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
        keep = i;
        break;
      }
    }
    std::string_view kept = line.substr(0, keep);
    if (keep < line.size())
      while (!kept.empty() && (kept.back() == ' ' || kept.back() == '\t')) kept.remove_suffix(1);
    out.append(kept);
    if (has_newline) out += '\n';
    begin = end + 1;
  }
  return out;
}

void check_storage_text(const std::string& text, const std::string& source, StorageSyntax syntax) {
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos)
    throw_error(source + ": the text holds a NUL byte at offset " + std::to_string(nul) +
                " (OpenCV would ignore everything after it)");
  // OpenCV picks its reader from the first bytes of a text in memory.
  if (starts_with(text, kYamlDirective)) {
    YamlLines(text, source).check();
    return;
  }
  const bool json = syntax == StorageSyntax::yaml_or_json;
  if (json && starts_with(text, "{")) return;
  throw_error(source + ": the text must start with the directive %YAML:1.0" + (json ? " (or with '{' for JSON)" : ""));
}

void open_storage_text(cv::FileStorage& storage, const std::string& text, const std::string& source,
                       StorageSyntax syntax) {
  check_storage_text(text, source, syntax);
  // OpenCV 4.6 keeps an inline "# comment" as part of a plain string or boolean value. What OpenCV
  // reads is checked too: the checks of the original text see what stripping removes (a lone
  // carriage return inside a comment), those of the stripped text the shape OpenCV parses.
  const std::string uncommented = text.front() == '{' ? text : strip_yaml_comments(text);
  if (uncommented != text) check_storage_text(uncommented, source, syntax);
  const std::string invalid = source + ": not valid " + (syntax == StorageSyntax::yaml_only ? "YAML" : "YAML or JSON");
  try {
    storage.open(uncommented, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const std::exception& e) {
    // cv::Exception, and std::length_error that OpenCV's reader lets escape on some malformed maps.
    throw_error(invalid + " (" + e.what() + ")");
  }
  if (!storage.isOpened()) throw_error(invalid);
}

}  // namespace parvis::detail
