// The small strict readers of parvis_lut (examples/lut_tool/): HSV/YUV box files, Bit-Bots colour
// spaces and YOLO labels, against hand-written expectations, and each refusal naming file and line.
#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lut_tool/bitbots_yaml.hpp"
#include "lut_tool/boxes.hpp"
#include "lut_tool/yolo.hpp"
#include "parvis/error.hpp"

namespace {

using parvis_lut::BoxClass;
using parvis_lut::BoxSpace;
using Box = std::array<int, 6>;

std::string refusal(const std::function<void()>& read) {
  try {
    read();
  } catch (const parvis::Error& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string box_refusal(const std::string& text, BoxSpace space = BoxSpace::hsv) {
  return refusal([&] { parvis_lut::parse_boxes(text, "b.yaml", space); });
}

TEST(LutToolBoxes, ReadsClassesBoxesAndCommentsAnywhere) {
  const std::string text =
      "# comments allowed\n"
      "ball:            # OpenCV 8-bit HSV, H 0..179\n"
      "  - [5, 35, 110, 255, 90, 255]     # h_lo h_hi s_lo s_hi v_lo v_hi\n"
      "  -   [ 0,10 ,1,2,3,4 ]\n"
      "\n"
      "   # an indented comment\n"
      "field:\n"
      "- [35, 90, 60, 255, 40, 255]\n"
      "red.wrap-2:\r\n"
      "\t- [170, 10, 100, 255, 50, 255]\r\n";
  const std::vector<BoxClass> classes = parvis_lut::parse_boxes(text, "b.yaml", BoxSpace::hsv);
  ASSERT_EQ(classes.size(), 3u);
  EXPECT_EQ(classes[0].name, "ball");
  EXPECT_EQ(classes[0].line, 2u);
  ASSERT_EQ(classes[0].boxes.size(), 2u);
  EXPECT_EQ(classes[0].boxes[0], (Box{5, 35, 110, 255, 90, 255}));
  EXPECT_EQ(classes[0].boxes[1], (Box{0, 10, 1, 2, 3, 4}));
  EXPECT_EQ(classes[1].name, "field");
  ASSERT_EQ(classes[1].boxes.size(), 1u);
  EXPECT_EQ(classes[1].boxes[0], (Box{35, 90, 60, 255, 40, 255}));
  EXPECT_EQ(classes[2].name, "red.wrap-2");  // a hue range through 0 is allowed
  EXPECT_EQ(classes[2].boxes[0], (Box{170, 10, 100, 255, 50, 255}));
  const auto hsv = parvis_lut::hsv_boxes(classes[2]);
  ASSERT_EQ(hsv.size(), 1u);
  EXPECT_EQ(hsv[0].h_lo, 170);
  EXPECT_EQ(hsv[0].h_hi, 10);
  EXPECT_EQ(hsv[0].v_hi, 255);
}

TEST(LutToolBoxes, YuvBoxesHaveNoWrapAndTheFullByteRange) {
  const auto classes = parvis_lut::parse_boxes("white:\n  - [200, 255, 0, 255, 0, 255]\n", "y.yaml", BoxSpace::yuv);
  ASSERT_EQ(classes.size(), 1u);
  EXPECT_EQ(classes[0].boxes[0], (Box{200, 255, 0, 255, 0, 255}));
  const auto yuv = parvis_lut::yuv_boxes(classes[0]);
  EXPECT_EQ(yuv[0].y_lo, 200);
  EXPECT_EQ(yuv[0].u_hi, 255);
  EXPECT_NE(box_refusal("w:\n  - [200, 100, 0, 255, 0, 255]\n", BoxSpace::yuv).find("b.yaml:2: y_lo 200 is above y_hi"),
            std::string::npos);
  // A hue of 200 is out of range in HSV but a Y of 200 is not.
  EXPECT_EQ(box_refusal("w:\n  - [0, 200, 0, 255, 0, 255]\n", BoxSpace::yuv), "(accepted)");
}

TEST(LutToolBoxes, EveryMistakeNamesFileAndLine) {
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"ball:\n  - [5, 35, 110, 255, 90]\n", "b.yaml:2: 5 numbers"},
      {"ball:\n  - [5, 35, 110, 255, 90, 255, 1]\n", "b.yaml:2: more than six numbers"},
      {"ball:\n  - [5, 35, 110, 255, 90, 255,]\n", "b.yaml:2: '' is not an integer"},
      {"ball:\n  - [5, 35, x, 255, 90, 255]\n", "b.yaml:2: 'x' is not an integer"},
      {"ball:\n  - [5, 35, 1.5, 255, 90, 255]\n", "b.yaml:2: '1.5' is not an integer"},
      {"ball:\n  - 5, 35, 110, 255, 90, 255\n", "b.yaml:2: expected '- [lo, hi"},
      {"ball:\n  -[5, 35, 110, 255, 90, 255]\n", "b.yaml:2: expected '- [lo, hi"},
      {"  - [5, 35, 110, 255, 90, 255]\n", "b.yaml:1: a box before any class name"},
      {"# x\nball:\nfield:\n  - [35, 90, 60, 255, 40, 255]\n", "b.yaml:2: class 'ball' has no boxes"},
      {"ball:\n  - [5, 35, 110, 255, 90, 255]\nfield:\n", "b.yaml:3: class 'field' has no boxes"},
      {"ball:\n  - [5, 35, 110, 255, 90, 255]\nball:\n  - [5, 35, 110, 255, 90, 255]\n",
       "b.yaml:3: class 'ball' again (first on line 1)"},
      {"  ball:\n  - [5, 35, 110, 255, 90, 255]\n", "b.yaml:1: a class name must start the line"},
      {"ball: [5, 35, 110, 255, 90, 255]\n", "b.yaml:1: expected a class name followed by ':'"},
      {"ball\n  - [5, 35, 110, 255, 90, 255]\n", "b.yaml:1: expected a class name followed by ':'"},
      {"ba ll:\n  - [5, 35, 110, 255, 90, 255]\n", "b.yaml:1: class name 'ba ll' holds ' '"},
      {":\n  - [5, 35, 110, 255, 90, 255]\n", "b.yaml:1: an empty class name"},
      {"ball:\n  - [5, 180, 110, 255, 90, 255]\n", "b.yaml:2: h_hi 180 is outside 0..179"},
      {"ball:\n  - [5, 35, 110, 256, 90, 255]\n", "b.yaml:2: s_hi 256 is outside 0..255"},
      {"ball:\n  - [5, 35, 110, 255, -1, 255]\n", "b.yaml:2: v_lo -1 is outside 0..255"},
      {"ball:\n  - [5, 35, 200, 100, 90, 255]\n", "b.yaml:2: s_lo 200 is above s_hi 100 (only hue may wrap)"},
      {"ball:\n  - [5, 35, 110, 255, 90, 9999999]\n", "b.yaml:2: '9999999' is not an integer"},
      {"", "b.yaml: no classes"},
      {"# only a comment\n\n", "b.yaml: no classes"},
  };
  for (const auto& c : cases) {
    const std::string message = box_refusal(c.text);
    EXPECT_NE(message.find(c.expected), std::string::npos) << "text:\n" << c.text << "\nmessage: " << message;
  }
}

TEST(LutToolBoxes, AMissingFileIsNamed) {
  const std::string message = refusal([] { parvis_lut::read_boxes("/nonexistent/boxes.yaml", BoxSpace::hsv); });
  EXPECT_NE(message.find("--hsv: cannot read '/nonexistent/boxes.yaml'"), std::string::npos) << message;
}

TEST(LutToolBitBotsYaml, ReadsTheirColourPickerFormAndTheFlatForm) {
  // As their config/color_spaces/*.yaml: one set under color_values, a trailing comma in each list.
  const auto nested = parvis_lut::parse_bitbots_colours(
      "color_values:\n    greenField:\n        red: [36,36,37,]\n        green: [49,51,50,]\n"
      "        blue: [10,11,12,]\n",
      "c.yaml");
  ASSERT_EQ(nested.size(), 3u);
  EXPECT_EQ(nested[0], (parvis_lut::Rgb{36, 49, 10}));
  EXPECT_EQ(nested[2], (parvis_lut::Rgb{37, 50, 12}));
  // Their colour picker's dict at the top level, a list over two lines, a block list, comments.
  const auto flat = parvis_lut::parse_bitbots_colours(
      "# picked at the venue\nred: [1, 2,\n      3]\ngreen:\n  - 4\n  - 5   # five\n  - 6\nblue: [7, 8, 9]\n",
      "c.yaml");
  ASSERT_EQ(flat.size(), 3u);
  EXPECT_EQ(flat[0], (parvis_lut::Rgb{1, 4, 7}));
  EXPECT_EQ(flat[2], (parvis_lut::Rgb{3, 6, 9}));
  const auto under_space =
      parvis_lut::parse_bitbots_colours("color_space:\n  red: [0]\n  green: [255]\n  blue: [128]\n", "c.yaml");
  ASSERT_EQ(under_space.size(), 1u);
  EXPECT_EQ(under_space[0], (parvis_lut::Rgb{0, 255, 128}));
}

TEST(LutToolBitBotsYaml, MistakesAreNamed) {
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"red: [1, 2]\ngreen: [1]\nblue: [1, 2]\n", "c.yaml: the lists differ in length (red 2, green 1, blue 2)"},
      {"red: [1]\ngreen: [1]\n", "c.yaml: no 'blue' list"},
      {"red: [1]\ngreen: [256]\nblue: [1]\n", "c.yaml:2: '256' is not a colour value 0..255"},
      {"red: [1]\ngreen: [1]\nblue: [1\n", "c.yaml: a list is not closed by ']'"},
      {"red: [1]\nred: [2]\ngreen: [1]\nblue: [1]\n", "c.yaml:2: 'red' again (first on line 1)"},
      {"red: [1] x\ngreen: [1]\nblue: [1]\n", "c.yaml:1: text after the list's ']'"},
      {"red: [1,,2]\n", "c.yaml:1: an empty item in the list"},
      {"red: 5\n", "c.yaml:1: 'red' must be a list of integers"},
      {"alpha: [1]\n", "c.yaml:1: unexpected key 'alpha'"},
      {"color_values:\n  a:\n    red: [1]\n    green: [1]\n    blue: [1]\n  b:\n", "c.yaml:6: unexpected key 'b'"},
      {"- 5\n", "c.yaml:1: a list item outside"},
      {"red: []\ngreen: []\nblue: []\n", "c.yaml: the lists are empty"},
      {"color_values:\nred: [1]\ngreen: [1]\nblue: [1]\n", "c.yaml:2: 'red' must be inside the colour set"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal([&] { parvis_lut::parse_bitbots_colours(c.text, "c.yaml"); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << "text:\n" << c.text << "\nmessage: " << message;
  }
}

TEST(LutToolYolo, BoxesCoverThePixelsWhoseCentresTheyHold) {
  // 0.25 +- 0.125 of 8 pixels: [1, 3) in x, so columns 1 and 2; all of 4 rows in y.
  const parvis_lut::PixelRect r = parvis_lut::pixel_rect({0, 0.25, 0.5, 0.25, 1.0}, 8, 4);
  EXPECT_EQ(r.x0, 1);
  EXPECT_EQ(r.x1, 3);
  EXPECT_EQ(r.y0, 0);
  EXPECT_EQ(r.y1, 4);
  // Boxes over the border are clipped; a box narrower than a pixel centre holds none.
  const parvis_lut::PixelRect out = parvis_lut::pixel_rect({0, 1.0, 0.0, 0.5, 0.5}, 8, 4);
  EXPECT_EQ(out.x0, 6);
  EXPECT_EQ(out.x1, 8);
  EXPECT_EQ(out.y0, 0);
  EXPECT_EQ(out.y1, 1);
  // x from 1.6 to 1.9: no centre (1.5, 2.5) inside.
  const parvis_lut::PixelRect thin = parvis_lut::pixel_rect({0, 0.21875, 0.5, 0.0375, 0.5}, 8, 4);
  EXPECT_EQ(thin.x1 - thin.x0, 0);
}

TEST(LutToolYolo, LabelLinesAreStrict) {
  const auto boxes = parvis_lut::parse_yolo_labels("0 0.5 0.5 0.1 0.2\n\n4 0.1 0.9 0.05 0.05\r\n", "l.txt");
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[1].id, 4);
  EXPECT_DOUBLE_EQ(boxes[0].h, 0.2);
  for (const std::string text : {"0 0.5 0.5 0.1\n", "x 0.5 0.5 0.1 0.1\n", "0 0.5 0.5 -0.1 0.1\n",
                                 "-1 0.5 0.5 0.1 0.1\n", "0 0.5 0.5 0.1 0.1 7\n", "0 nan 0.5 0.1 0.1\n"}) {
    const std::string message = refusal([&] { parvis_lut::parse_yolo_labels("0 0.5 0.5 0.1 0.1\n" + text, "l.txt"); });
    EXPECT_NE(message.find("l.txt:2: expected 'class x_centre"), std::string::npos) << text << message;
  }
}

}  // namespace
