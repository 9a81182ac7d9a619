#pragma once
// Debug pictures of the last frame a Perception processed (downloads its intermediate images; for
// tools and tests, not for the per-frame path). docs/pipelines/pipelines.md says how to read them.

#include <opencv2/core.hpp>

#include "parvis/detections.hpp"
#include "parvis/perception.hpp"

namespace parvis {

// One CV_8UC3 (BGR) panel of 2 x 4 tiles, 2048 x 976 pixels for any depth size. Each tile is
// 512 x 488: a 24-row title strip (background BGR 48, 48, 48, the title in white, nothing else), a
// 512 x 424 picture area, and a 40-row legend strip for what the picture's colours mean. A
// depth-sized picture is scaled by min(512 / width, 424 / height) and centred in its area.
// Top row: the registered colour with each ball circled in red (BGR 0, 0, 255) at its pixel and
// labelled with its distance from the robot-frame origin in m ("air" when in the air); the LUT
// segmentation (a pixel shows its lowest class bit; the legend names the table's classes); the
// ball mask after morphology (before it when the morphology is empty); the ball mask's
// components, a colour each, with the balls circled in red. Bottom row, the ground grid seen from
// above (x forward up, y left to the left, axes in m, a scale bar, the robot as a magenta
// triangle, BGR 255, 0, 255, at the robot-frame origin pointing along +x, the depth camera's
// horizontal field of view as grey lines): the height bands coloured as in the paper's Fig. 7
// (a cell shows its highest band with points: green low, blue mid, yellow high; the legend gives
// the bands' heights from the grid's band edges), the object map, and the Gaussian-filtered map
// with the obstacles marked with their class and distance (robots green, tall obstacles cyan) and
// the balls as red circles with their distance;
// last, the detections as text, with the backend and, when profiled, the frame's total stage time.
cv::Mat debug_panel(const Perception& perception, const Detections& detections);

}  // namespace parvis
