#pragma once
// Image reading for parvis_lut: colour images in a table's channel order, u8 masks, and the
// Bit-Bots plane images, whose size is checked from the PNG header before anything is decoded.
#include <array>
#include <cstdint>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "parvis/error.hpp"
#include "parvis/lut.hpp"

namespace parvis_lut {

// A colour image as the table indexes it: OpenCV reads BGR; an RGB table gets it swapped.
inline cv::Mat read_colour(const std::string& path, parvis::ChannelOrder order, const std::string& what) {
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) parvis::detail::throw_error(what + ": cannot read image '" + path + "'");
  if (order == parvis::ChannelOrder::rgb) cv::cvtColor(image, image, cv::COLOR_BGR2RGB);
  return image;
}

inline cv::Mat read_mask(const std::string& path, const std::string& what) {
  cv::Mat mask = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (mask.empty()) parvis::detail::throw_error(what + ": cannot read mask '" + path + "'");
  if (mask.type() != CV_8UC1)
    parvis::detail::throw_error(
        what + ": mask '" + path + "' must be 8-bit with one channel (non-zero = the class), got " +
        std::to_string(mask.channels()) + " channel(s) of " + (mask.depth() == CV_8U ? "8" : "more than 8") + " bits");
  return mask;
}

// Width and height from a PNG's IHDR chunk; throws when the file is no PNG.
inline std::array<std::uint32_t, 2> png_size(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) parvis::detail::throw_error(what + ": cannot read '" + path + "'");
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  bool png = in.gcount() == static_cast<std::streamsize>(sizeof head);
  for (int i = 0; png && i < 8; ++i) png = head[i] == signature[i];
  png = png && head[12] == 'I' && head[13] == 'H' && head[14] == 'D' && head[15] == 'R';
  if (!png) parvis::detail::throw_error(what + ": '" + path + "' is not a PNG");
  auto be32 = [&](int at) {
    return std::uint32_t{head[at]} << 24 | std::uint32_t{head[at + 1]} << 16 | std::uint32_t{head[at + 2]} << 8 |
           std::uint32_t{head[at + 3]};
  };
  return {be32(16), be32(20)};
}

// A Bit-Bots table image: three 256x256 planes side by side, grey or grey+alpha; the grey is read.
inline cv::Mat read_bitbots_planes(const std::string& path) {
  const auto size = png_size(path, "--bitbots");
  if (size[0] != 768 || size[1] != 256)
    parvis::detail::throw_error("--bitbots: '" + path + "' is " + std::to_string(size[0]) + "x" +
                                std::to_string(size[1]) + ", a Bit-Bots table is 768x256 (three 256x256 planes)");
  cv::Mat planes = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (planes.empty() || planes.cols != 768 || planes.rows != 256)
    parvis::detail::throw_error("--bitbots: cannot decode '" + path + "'");
  return planes;
}

}  // namespace parvis_lut
