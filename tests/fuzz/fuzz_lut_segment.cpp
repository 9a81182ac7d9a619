// libFuzzer harness: fuzzed image sizes, strides, ROIs, formats, table bits and pixel bytes through
// lut_segment on the CPU backend. Invalid combinations must raise parvis::Error; valid ones must
// match the table read per pixel and never touch memory outside the views.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fuzz_input.hpp"
#include "parvis/error.hpp"
#include "parvis/lut_segment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const parvis::Executor ex = parvis::Executor::cpu(2);
  parvis_fuzz::Input in(data, size);
  const int width = in.pick(0, 80), height = in.pick(0, 40);
  const auto format = in.pick_of(
      {parvis::PixelFormat::bgr8, parvis::PixelFormat::rgb8, parvis::PixelFormat::bgrx8, parvis::PixelFormat::u8});
  const std::size_t bpp = parvis::bytes_per_pixel(format);
  const long wanted_stride = static_cast<long>(static_cast<std::size_t>(width) * bpp) + in.pick(-3, 9);
  const std::size_t stride = static_cast<std::size_t>(wanted_stride < 0 ? 0 : wanted_stride);
  // Up to 5 bits per channel keeps each run fast; the bit-width arithmetic is the same at 8.
  const parvis::LutBits bits{in.pick(1, 5), in.pick(1, 5), in.pick(1, 5)};
  const auto order = in.pick(0, 1) ? parvis::ChannelOrder::rgb : parvis::ChannelOrder::bgr;
  const int out_width = in.pick(0, 1) ? width : in.pick(0, 80);

  std::vector<std::uint8_t> pixels(stride * static_cast<std::size_t>(height) + 1);
  in.fill(pixels);
  try {
    parvis::Lut lut(order, bits);
    lut.add_class("a");
    lut.add_class("b");
    for (std::size_t i = 0; i < lut.cells(); ++i) lut.data()[i] = static_cast<std::uint8_t>(i % 4);
    const parvis::DeviceLut table(ex, lut);
    const parvis::Image colour = ex.wrap({pixels.data(), width, height, stride, format});
    std::vector<std::uint8_t> out(static_cast<std::size_t>(out_width) * height + 1, 0xEE);
    const parvis::Image mask =
        ex.wrap({out.data(), out_width, height, static_cast<std::size_t>(out_width), parvis::PixelFormat::u8});
    parvis::lut_segment(ex, colour, table, mask);
    ex.finish();
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const std::uint8_t* p =
            pixels.data() + static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x) * bpp;
        if (out[static_cast<std::size_t>(y) * out_width + x] != lut.classify(p[0], p[1], p[2])) std::abort();
      }
    if (out.back() != 0xEE) std::abort();
  } catch (const parvis::Error&) {
  }
  return 0;
}
