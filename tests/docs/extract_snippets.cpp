// Turns the code blocks of one markdown page into a C++ file of parvis_doc_snippets
// (tests/docs/CMakeLists.txt), so that a snippet of the docs that stops compiling fails the build:
//   ```cpp                 a function snippet_<page>_<n>() whose body is the block; its #include
//                          lines are hoisted to the file's top, so the block needs no prelude
//   ```cpp run             the same, and the test also runs it (no files, well under a second)
//   ```cpp skip-compile... not extracted: a fragment that cannot compile by nature (the reason follows)
//   ```yaml <loader>       a text the test writes to a file and loads with that loader
//   ```yaml fragment...   not extracted: part of a file, not a whole one (the reason follows)
// Other languages (sh, cmake, c for OpenCL C, plain text) are left alone; C++ under another name
// (c++, cxx, ...) and unknown words after cpp or yaml are errors, so that nothing escapes by a typo.
//
// Usage: extract_snippets <page.md> <name> <out.cpp>; <name> (the page's path in the repository)
// names the functions and the messages. Host program only: it links nothing of parvis.

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const std::set<std::string> yaml_loaders{"perception-config", "colour-config", "scene", "sequence", "lut-hsv-boxes"};
const std::set<std::string> other_cpp_names{"c++", "cxx", "cc", "cplusplus", "hpp", "h++"};
const char* const raw_delimiter = "parvis_yaml";

struct Block {
  std::string language;
  std::vector<std::string> words;  // the info string after the language
  int fence_line = 0;              // 1-based line of the opening fence
  std::vector<std::string> lines;
};

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

std::vector<std::string> split_words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string identifier(const std::string& name) {
  std::string id;
  for (const char c : name) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "_" + id;
  return id;
}

// A C++ string literal of `text`, for names and #line paths.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Fenced blocks with backticks (``` or longer, possibly indented as in a list item); lines of a
// block lose up to the fence's indentation.
std::vector<Block> read_blocks(std::istream& in, const std::string& name) {
  std::vector<Block> blocks;
  bool inside = false;
  std::size_t fence_length = 0, indent = 0;
  Block block;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(' ');
    const bool fence = first != std::string::npos && line.compare(first, 3, "```") == 0;
    std::size_t ticks = 0;
    if (fence) {
      const auto end = line.find_first_not_of('`', first);
      ticks = (end == std::string::npos ? line.size() : end) - first;
    }
    if (!inside) {
      if (!fence) continue;
      inside = true;
      fence_length = ticks;
      indent = first;
      block = Block{};
      block.fence_line = number;
      block.words = split_words(line.substr(first + ticks));
      if (!block.words.empty()) {
        block.language = lower(block.words.front());
        block.words.erase(block.words.begin());
      }
      continue;
    }
    if (fence && ticks >= fence_length && trim(line.substr(first + ticks)).empty()) {
      inside = false;
      blocks.push_back(block);
      continue;
    }
    const auto strip = std::min(indent, first == std::string::npos ? line.size() : first);
    block.lines.push_back(line.substr(strip));
  }
  if (inside) throw std::runtime_error(name + ":" + std::to_string(block.fence_line) + ": the fence is never closed");
  return blocks;
}

bool is_include(const std::string& line) {
  const std::string text = trim(line);
  if (text.empty() || text[0] != '#') return false;
  return trim(text.substr(1)).compare(0, 7, "include") == 0;
}

struct Output {
  std::vector<std::string> includes;
  std::ostringstream body;
  int cpp_blocks = 0, compiled = 0, run = 0, yaml_blocks = 0, yaml_loaded = 0;
};

void add_cpp(const Block& block, const std::string& name, const std::string& path, Output& out) {
  const int n = ++out.cpp_blocks;
  const std::string where = name + ":" + std::to_string(block.fence_line);
  bool run = false;
  if (!block.words.empty()) {
    const std::string& word = block.words.front();
    if (word.compare(0, 12, "skip-compile") == 0) {
      if (block.words.size() < 2 && word.size() <= 13)
        throw std::runtime_error(where + ": skip-compile needs its reason after it on the fence line");
      return;
    }
    if (word != "run" || block.words.size() > 1)
      throw std::runtime_error(where + ": unknown words after cpp: '" + trim(block.words.front()) +
                               "' (expected nothing, run or skip-compile <why>)");
    run = true;
  }
  const std::string function = "snippet_" + identifier(name) + "_" + std::to_string(n);
  out.body << "\nnamespace " << function << " {\nvoid " << function << "() {\n";
  out.body << "#line " << block.fence_line + 1 << " " << quoted(path) << "\n";
  for (const std::string& line : block.lines) {
    if (is_include(line)) {
      const std::string text = trim(line);
      bool seen = false;
      for (const std::string& include : out.includes) seen = seen || include == text;
      if (!seen) out.includes.push_back(text);
      out.body << "\n";  // keeps the #line numbering
    } else {
      out.body << line << "\n";
    }
  }
  out.body << "}\nconst parvis_doc::Registration registration{parvis_doc::CppSnippet{" << quoted(function) << ", "
           << quoted(where) << ", &" << function << ", " << (run ? "true" : "false") << "}};\n}  // namespace "
           << function << "\n";
  ++out.compiled;
  out.run += run ? 1 : 0;
}

void add_yaml(const Block& block, const std::string& name, Output& out) {
  const int n = ++out.yaml_blocks;
  const std::string where = name + ":" + std::to_string(block.fence_line);
  if (block.words.empty())
    throw std::runtime_error(where +
                             ": a yaml block names its loader (perception-config, colour-config, scene, sequence, "
                             "lut-hsv-boxes) or is a fragment");
  const std::string& loader = block.words.front();
  if (loader.compare(0, 8, "fragment") == 0) {
    if (block.words.size() < 2 && loader.size() <= 9)
      throw std::runtime_error(where + ": fragment needs its reason after it on the fence line");
    return;
  }
  if (yaml_loaders.count(loader) == 0 || block.words.size() > 1)
    throw std::runtime_error(
        where + ": unknown yaml loader '" + loader +
        "' (expected perception-config, colour-config, scene, sequence, lut-hsv-boxes or fragment)");
  std::string text;
  for (const std::string& line : block.lines) text += line + "\n";
  if (text.find(std::string(")") + raw_delimiter + "\"") != std::string::npos)
    throw std::runtime_error(where + ": the block holds the raw string's end )" + std::string(raw_delimiter) + "\"");
  const std::string id = "yaml_" + identifier(name) + "_" + std::to_string(n);
  out.body << "\nnamespace " << id << " {\nconst parvis_doc::Registration registration{parvis_doc::YamlSnippet{"
           << quoted(id) << ", " << quoted(where) << ", " << quoted(loader) << ", R\"" << raw_delimiter << "(" << text
           << ")" << raw_delimiter << "\"}};\n}  // namespace " << id << "\n";
  ++out.yaml_loaded;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: extract_snippets <page.md> <name> <out.cpp>\n";
    return 2;
  }
  const std::string path = argv[1], name = argv[2], target = argv[3];
  try {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot be read");
    Output out;
    for (const Block& block : read_blocks(in, name)) {
      const std::string where = name + ":" + std::to_string(block.fence_line);
      if (block.language == "cpp") {
        add_cpp(block, name, path, out);
      } else if (block.language == "yaml" || block.language == "yml") {
        add_yaml(block, name, out);
      } else if (other_cpp_names.count(block.language) != 0) {
        throw std::runtime_error(where + ": fence C++ as ```cpp so that it is compiled");
      }
    }
    std::ofstream file(target);
    file << "// Generated by extract_snippets from " << name << ": edit the markdown, not this file.\n"
         << "// " << out.compiled << " of " << out.cpp_blocks << " cpp blocks compiled (" << out.run << " run), "
         << out.yaml_loaded << " of " << out.yaml_blocks << " yaml blocks loaded.\n"
         << "#include \"doc_snippets.hpp\"\n\n";
    for (const std::string& include : out.includes) file << include << "\n";
    file << out.body.str();
    if (!file.flush()) throw std::runtime_error(target + ": cannot be written");
  } catch (const std::exception& error) {
    std::cerr << "extract_snippets: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
