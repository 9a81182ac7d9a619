// parvis_doc_snippets: every ```cpp block of the README and docs/ is compiled into this binary
// (extract_snippets.cpp); it runs the ```cpp run ones and loads every ```yaml block with the loader
// its fence names. Any exception fails it, naming the page and line of the block.

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "doc_snippets.hpp"
#include "lut_tool/boxes.hpp"
#include "parvis/colour_detector.hpp"
#include "parvis/perception.hpp"
#include "parvis/sim/scene.hpp"
#include "parvis/sim/sequence.hpp"

namespace parvis_doc {
namespace {

std::vector<CppSnippet>& cpp_snippets() {
  static std::vector<CppSnippet> table;
  return table;
}

std::vector<YamlSnippet>& yaml_snippets() {
  static std::vector<YamlSnippet> table;
  return table;
}

// The loaders read files, as a reader's program would; the name keeps the extension the formats
// document (.yaml / .yml make no difference to cv::FileStorage).
void load_yaml(const YamlSnippet& snippet, const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / (std::string(snippet.name) + ".yaml");
  {
    std::ofstream file(path);
    file << snippet.text;
    if (!file.flush()) throw std::runtime_error(path.string() + ": cannot be written");
  }
  const std::string loader = snippet.loader;
  if (loader == "perception-config") {
    parvis::PerceptionConfig::load(path.string());
  } else if (loader == "colour-config") {
    parvis::ColourDetectorConfig::load(path.string());
  } else if (loader == "scene") {
    parvis::sim::Scene::load(path.string());
  } else if (loader == "sequence") {
    parvis::sim::Sequence::load(path.string());
  } else if (loader == "lut-hsv-boxes") {
    if (parvis_lut::read_boxes(path.string(), parvis_lut::BoxSpace::hsv).empty())
      throw std::runtime_error(path.string() + ": no classes");
  } else {
    throw std::runtime_error("no loader named '" + loader + "'");
  }
}

}  // namespace

void add(const CppSnippet& snippet) { cpp_snippets().push_back(snippet); }
void add(const YamlSnippet& snippet) { yaml_snippets().push_back(snippet); }

}  // namespace parvis_doc

int main() {
  using parvis_doc::cpp_snippets;
  using parvis_doc::yaml_snippets;
  int failures = 0, ran = 0;
  for (const auto& snippet : cpp_snippets()) {
    if (!snippet.run) continue;
    std::printf("run   %s (%s)\n", snippet.name, snippet.where);
    std::fflush(stdout);
    try {
      snippet.function();
      ++ran;
    } catch (const std::exception& error) {
      std::printf("FAIL  %s (%s): %s\n", snippet.name, snippet.where, error.what());
      ++failures;
    }
  }
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("parvis_doc_snippets_" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  int loaded = 0;
  for (const auto& snippet : yaml_snippets()) {
    std::printf("load  %s (%s) as %s\n", snippet.name, snippet.where, snippet.loader);
    try {
      parvis_doc::load_yaml(snippet, folder);
      ++loaded;
    } catch (const std::exception& error) {
      std::printf("FAIL  %s (%s): %s\n", snippet.name, snippet.where, error.what());
      ++failures;
    }
  }
  std::filesystem::remove_all(folder);
  std::printf("%zu cpp snippets compiled, %d of them run; %d of %zu yaml snippets loaded; %d failed\n",
              cpp_snippets().size(), ran, loaded, yaml_snippets().size(), failures);
  // An empty table means the extraction broke, not that the docs are fine.
  if (cpp_snippets().empty() || yaml_snippets().empty()) {
    std::printf("FAIL  no snippets were registered\n");
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
