#pragma once
// cv::Mat <-> parvis host views, without copying. A view is only a window: the Mat must outlive
// it (and any Image wrapping it).

#include <opencv2/core.hpp>

#include "parvis/error.hpp"
#include "parvis/host_view.hpp"

namespace parvis {

// The pixel format a Mat type holds; 3-channel 8-bit Mats are taken as BGR unless `colour` says
// rgb8, 3-channel float Mats as point clouds.
inline PixelFormat format_of(const cv::Mat& mat, PixelFormat colour = PixelFormat::bgr8) {
  switch (mat.type()) {
    case CV_8UC1:
      return PixelFormat::u8;
    case CV_8UC3:
      detail::require(colour == PixelFormat::bgr8 || colour == PixelFormat::rgb8, "format_of", "colour",
                      "must be bgr8 or rgb8 for a CV_8UC3 Mat");
      return colour;
    case CV_8UC4:
      return PixelFormat::bgrx8;
    case CV_16UC1:
      return PixelFormat::u16;
    case CV_32SC1:
      return PixelFormat::s32;
    case CV_32FC1:
      return PixelFormat::f32;
    case CV_32FC3:
      return PixelFormat::xyz_f32;
    default:
      break;
  }
  detail::throw_error("format_of: mat has OpenCV type " + std::to_string(mat.type()) +
                      ", which no parvis pixel format matches");
}

inline HostView host_view(cv::Mat& mat, PixelFormat colour = PixelFormat::bgr8) {
  return {mat.data, mat.cols, mat.rows, mat.step[0], format_of(mat, colour)};
}

inline ConstHostView host_view(const cv::Mat& mat, PixelFormat colour = PixelFormat::bgr8) {
  return {mat.data, mat.cols, mat.rows, mat.step[0], format_of(mat, colour)};
}

inline int cv_type_of(PixelFormat format) {
  switch (format) {
    case PixelFormat::u8:
      return CV_8UC1;
    case PixelFormat::u16:
      return CV_16UC1;
    case PixelFormat::s32:
      return CV_32SC1;
    case PixelFormat::u32:
      return CV_32SC1;  // OpenCV has no unsigned 32-bit type; same bytes
    case PixelFormat::f32:
      return CV_32FC1;
    case PixelFormat::bgr8:
    case PixelFormat::rgb8:
      return CV_8UC3;
    case PixelFormat::bgrx8:
      return CV_8UC4;
    case PixelFormat::xyz_f32:
      return CV_32FC3;
  }
  return -1;
}

// A Mat header over host memory (no copy).
inline cv::Mat as_mat(const HostView& view) {
  return cv::Mat(view.height, view.width, cv_type_of(view.format), view.data, view.stride);
}

}  // namespace parvis
