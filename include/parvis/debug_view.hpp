#pragma once
// Debug pictures of the last frame a Perception processed (downloads its intermediate images; for
// tools and tests, not for the per-frame path).

#include <opencv2/core.hpp>

#include "parvis/detections.hpp"
#include "parvis/perception.hpp"

namespace parvis {

// One BGR panel of 2 x 4 tiles: registered colour, LUT segmentation, the ball mask after
// morphology, the labels coloured with the ball centres marked; the ground-grid height bands
// coloured as in the paper's Fig. 7 (green low, blue mid, yellow high), the object map, the
// Gaussian-filtered map with the obstacles marked, and a legend of the detections.
cv::Mat debug_panel(const Perception& perception, const Detections& detections);

}  // namespace parvis
