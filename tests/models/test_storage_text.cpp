// The checks every YAML text passes before cv::FileStorage reads it (src/models/storage_text.cpp). The
// texts that OpenCV 4.6 never returns on are only ever given to the checks here, never to OpenCV, so
// a broken check fails these tests instead of hanging them.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "models/storage_text.hpp"
#include "parvis/error.hpp"
#include "parvis/perception.hpp"
#include "parvis/sim/scene.hpp"
#include "test_images.hpp"

namespace {

using parvis::detail::check_storage_text;
using parvis::detail::StorageSyntax;

std::string refusal(const std::string& text, StorageSyntax syntax = StorageSyntax::yaml_only) {
  try {
    check_storage_text(text, "t.yaml", syntax);
  } catch (const parvis::Error& e) {
    return e.what();
  }
  return "(accepted)";
}

#ifdef PARVIS_DATA_DIR  // only the real calibration files are read back whole
std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
#endif

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Each of these makes cv::FileStorage::open (OpenCV 4.6.0) loop forever: run by hand, outside the
// tests, every one did not return within seconds. The first two were found by the fuzzers.
const std::vector<std::string> kOpenCvHangs = {
    "%YAML:1.0\n  m: 9\nob--\n  b",
    std::string("%YAML:1.0\n----sim-sAML:1.0\n----sim-scene\nversion: 1\nobserver: n: 1\nobserv\x0f"),
    "%YAML:1.0\na: 1\n...\n-x\n",          // text after an explicit document end
    "%YAML:1.0\n- 1\n...\n- 2\n",          // a top-level sequence
    "%YAML:1.0\n  a: 1\nbc -x\nz\n",       // a line indented less than the top-level mapping
    "%YAML:1.0\n---\n{a: 1}\nbc -x\nz\n",  // a top-level flow mapping
    "%YAML:1.0\n---\n[1]\nbc -x\nz\n",     // a top-level flow sequence
    "%YAML:1.0\n--- a: 1\nb: -\nz\n",      // a mapping that starts on the '---' line
    "%YAML:1.0\n---\n  %x: 1\nab -\nz\n",  // a '%' key after '---' (not a directive there)
    "%YAML:1.0\n---\n...\n-x\n",           // an empty document
    "%YAML:1.0\na: 1\n...-\n# c\n\n",      // a document end with more on its line
    // base64 rows of junk, found by fuzz_storage_text
    "%YAML:1.0\nb: !!binary |\n  AAAA\n  %x%x%x%x%x%x%x%x!!binary |\n  AAAA\n!!binary |\n  AAAA\n!!binary |\n"
    "  AAAA\nb: ",
};

TEST(StorageText, TextsThatHangOpenCvAreRefused) {
  for (const std::string& text : kOpenCvHangs) {
    SCOPED_TRACE(testing::PrintToString(text));
    const std::string message = refusal(text);
    EXPECT_TRUE(contains(message, "t.yaml: line ")) << message;
    EXPECT_EQ(refusal(text, StorageSyntax::yaml_or_json), message);
  }
}

TEST(StorageText, WhatOpenCvWritesIsAccepted) {
  cv::FileStorage out(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  out << "matrix" << cv::Mat::eye(3, 3, CV_64F) << "list"
      << "[" << 1 << 2 << "{"
      << "k" << 3 << "}"
      << "]";
  out << "nested"
      << "{"
      << "name"
      << "with: colon"
      << "deeper"
      << "{"
      << "x" << 1.5 << "}"
      << "}";
  const std::string written = out.releaseAndGetString();
  EXPECT_EQ(refusal(written), "(accepted)") << written;
  const std::string scene = parvis::sim::default_scene().to_yaml();
  EXPECT_EQ(refusal(scene), "(accepted)");
#ifdef PARVIS_DATA_DIR
  for (const char* file : {"calib_color.yaml", "calib_ir.yaml", "calib_pose.yaml", "calib_depth.yaml"}) {
    const std::string text = file_text(parvis_test::data_path("kinect2_calib/196605135147/") + file);
    EXPECT_EQ(refusal(text), "(accepted)") << file;
  }
#endif
}

TEST(StorageText, HandWrittenFormsAreAccepted) {
  const char* texts[] = {
      "%YAML:1.0\na: 1\n",
      "%YAML:1.0\n---\na: 1\nb:\n  c: [1, 2]\n  d: { e: 3 }\n",
      "%YAML 1.2\n# a comment\n\n---   # starts here\n# another\nkey_1: x\n   # indented comment\nk2: 2\n",
      "%YAML:1.0\r\n---\r\na: 1\r\nb: 2\r\n",         // Windows line ends
      "%YAML:1.0\n  a: 1\n  b:\n    - 1\n    - 2\n",  // the whole mapping indented
      "%YAML:1.0\na: 1\n...\n# trailing comment\n\n",
      "%YAML:1.0\na:\n- 1\n- 2\n",
  };
  for (const char* text : texts) EXPECT_EQ(refusal(text), "(accepted)") << testing::PrintToString(text);
  EXPECT_EQ(refusal("{\"a\": 1}", StorageSyntax::yaml_or_json), "(accepted)");
}

TEST(StorageText, RefusalsNameTheLineAndTheProblem) {
  EXPECT_TRUE(contains(refusal(std::string("%YAML:1.0\na: 1\n\0b: 2\n", 21)),
                       "t.yaml: the text holds a NUL byte at offset 15"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\na: 1\rb: 2\n"), "t.yaml: line 2 holds a carriage return"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\na: 1\n---\nb: 2\n"), "line 3 starts a second YAML document"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\n  a: 1\n b: 2\n"), "line 3 is indented less than the first key (line 2)"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\na: 1\n...\nb: 2\n"), "line 4 follows the document end '...'"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\n- 1\n"), "line 2 starts with '-': the top level must be a block mapping"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\n---\n---\na: 1\n"), "line 3 has a second '---'"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\n---x\n"), "line 2 '---' must stand alone"));
  EXPECT_TRUE(contains(refusal("%YAML:1.0\na: 1\n... x\n"), "line 3 '...' must stand alone"));
  for (const char* tag : {"!!binary |", "!^binary |", "!<tag:yaml.org,2002:binary> |"})
    EXPECT_TRUE(contains(refusal(std::string("%YAML:1.0\na: 1\nb: ") + tag + "\n  AAAA\n"),
                         "line 3 holds base64 data (a !!binary tag)"))
        << tag;
  EXPECT_TRUE(contains(refusal("a: 1\n"), "t.yaml: the text must start with the directive %YAML:1.0"));
  EXPECT_TRUE(contains(refusal("{\"a\": 1}"), "must start with the directive %YAML:1.0"));
  EXPECT_TRUE(contains(refusal("<?xml version=\"1.0\"?>", StorageSyntax::yaml_or_json), "(or with '{' for JSON)"));
}

// The public readers go through the checks: a lone carriage return, which OpenCV itself would take
// as the end of the line and so silently drop "b", is refused by each with the line named.
TEST(StorageText, EveryReaderChecksItsText) {
  const std::string dropped = "%YAML:1.0\n---\nprofile: false\rball: 3\n";
  EXPECT_THROW(
      try { parvis::PerceptionConfig::parse(dropped, "pipeline.yaml"); } catch (const parvis::Error& e) {
        EXPECT_TRUE(contains(e.what(), "pipeline.yaml: line 3 holds a carriage return")) << e.what();
        throw;
      },
      parvis::Error);
  EXPECT_THROW(
      try { parvis::sim::Scene::parse(dropped); } catch (const parvis::Error& e) {
        EXPECT_TRUE(contains(e.what(), "sim scene: line 3 holds a carriage return")) << e.what();
        throw;
      },
      parvis::Error);
}

// People write YAML with comments after values; OpenCV 4.6 keeps such a comment inside a plain
// string or boolean ("bgr8   # bgr8 | ..."), so parvis removes comments before OpenCV reads.
TEST(StorageText, InlineCommentsAreNotPartOfValues) {
  using parvis::detail::strip_yaml_comments;
  EXPECT_EQ(strip_yaml_comments("%YAML:1.0\n# whole line\na: bgr8   # bgr8 | rgb8\nb: 'x # y'  # z\nc: team#1\n"),
            "%YAML:1.0\n\na: bgr8\nb: 'x # y'\nc: team#1\n");
  EXPECT_EQ(strip_yaml_comments("a: \"q # r\"\t# s\nb: 1"), "a: \"q # r\"\nb: 1");
  const parvis::PerceptionConfig config = parvis::PerceptionConfig::parse(
      "%YAML:1.0\n---\nprofile: false   # no timings\nregistration:\n  colour_format: rgb8   # bgr8 | rgb8 | bgrx8\n",
      "pipeline.yaml");
  EXPECT_FALSE(config.profile);
  EXPECT_EQ(config.registration.colour_format, parvis::PixelFormat::rgb8);
  // A comment changes no line number: the error still names the line the user sees.
  EXPECT_THROW(
      try {
        parvis::PerceptionConfig::parse("%YAML:1.0\n---\n# c\nprofile: maybe  # c\n", "pipeline.yaml");
      } catch (const parvis::Error& e) {
        EXPECT_TRUE(contains(e.what(), "profile")) << e.what();
        EXPECT_FALSE(contains(e.what(), "# c")) << e.what();
        throw;
      },
      parvis::Error);
}

}  // namespace
