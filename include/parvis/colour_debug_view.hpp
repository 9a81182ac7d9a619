#pragma once
// A debug picture of the last frame a ColourDetector processed (downloads its class mask; for tools
// and tests, not for the per-frame path). docs/pipelines/pipelines.md says how to read it.

#include <opencv2/core.hpp>

#include "parvis/colour_detector.hpp"

namespace parvis {

// One CV_8UC3 picture, 2 * width x (height + 84 * k) pixels with k = max(1, width / 640) (integer
// division; strips and text grow with k): a 24 * k-row title strip (background BGR 48, 48, 48,
// the titles in white, nothing else), two frame-sized tiles side by side, and a 60 * k-row legend
// strip below them. Left, the frame with: the boundary points (cyan dots), the convex hull (yellow
// line), every ball candidate's box (accepted: thick green, BGR 0, 255, 0, labelled with its score
// and, when the candidate has a ground point, its ground distance in m; rejected: thin grey, with
// its score when it scored above 0.1), the accepted obstacles with their scores (red; dents
// magenta); its legend names these colours with the counts. Right, the LUT segmentation in false
// colours (ball orange, line white, field green, dark (robot colour) blue, unclassified black); its
// legend names the classes the table holds. `frame` is the picture the detector saw, 8-bit with 3 channels, drawn as
// given (bgr8 shows true colours); a frame of another type or size is an Error naming `frame`.
cv::Mat colour_debug_picture(const cv::Mat& frame, const ColourDetector& detector, const ColourDetections& detections);

}  // namespace parvis
