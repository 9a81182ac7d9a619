// The AVX2 map pass (parvis/cpu/registration.hpp, map_rows_avx2) of both camera models against
// the scalar map_rows, bit for bit, on every output. The generic rig runs with and without lens
// distortion of the colour camera, a depth shift and a rotated, translated colour camera. The backend tests reach only
// the AVX2 pass on this machine and only at 512 columns, so this compares the two bodies directly: random tables (no
// sample, y_c outside, positions outside on both sides), random depth with out-of-range, zero, NaN and infinite
// samples, odd widths that leave a scalar tail, padded strides, u16 and f32 depth, 3 and 4 colour channels, with and
// without the colour copy and LUT.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "parvis/cpu/registration.hpp"
#include "test_images.hpp"

#if PARVIS_REGISTRATION_AVX2

namespace {

using parvis::PixelFormat;
using parvis_test::HostImage;
namespace cpu = parvis::cpu;

struct Outputs {
  HostImage undistorted, index, registered, cloud, classes;
  std::vector<std::int32_t> position;
  std::vector<cpu::RowSpan> rows;
  Outputs(int w, int h, PixelFormat colour)
      : undistorted(w, h, PixelFormat::f32, 12),
        index(w, h, PixelFormat::s32, 4),
        registered(w, h, colour, 5),
        cloud(w, h, PixelFormat::xyz_f32, 8),
        classes(w, h, PixelFormat::u8, 3),
        position(static_cast<std::size_t>(w) * h, 12345),
        rows(static_cast<std::size_t>(h), cpu::RowSpan{7, 7}) {}
  cpu::RegistrationViews views() {
    return {undistorted.view(), index.view(),    registered.view(), cloud.view(),
            classes.view(),     position.data(), rows.data()};
  }
};

void expect_same_bytes(const HostImage& a, const HostImage& b, const char* what) {
  const parvis::ConstHostView va = a.view(), vb = b.view();
  for (int y = 0; y < va.height; ++y)
    ASSERT_EQ(0, std::memcmp(va.row(y), vb.row(y), va.row_bytes())) << what << " differs in row " << y;
}

enum class Model { kinect, generic, generic_distorted };

template <typename Depth, int Channels, bool ColourNow>
void compare(int w, int h, unsigned seed, bool with_lut, Model model = Model::kinect) {
  std::mt19937 rng(seed);
  const int cw = 97, ch = 61;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<std::int32_t> sample(n), y_c(n);
  std::vector<float> map_x(n);
  std::uniform_int_distribution<int> pick(0, 99), sx(0, w - 1), sy(0, h - 1), row(0, ch - 1);
  std::uniform_real_distribution<float> mx(-0.7f, 0.8f);
  for (std::size_t i = 0; i < n; ++i) {
    sample[i] = pick(rng) < 5 ? cpu::no_position : cpu::pack_position(sx(rng), sy(rng));
    y_c[i] = pick(rng) < 5 ? -1 : row(rng);
    map_x[i] = mx(rng);
  }
  // Padding 8: a padded stride that keeps float rows 4-byte aligned, as the public API demands.
  HostImage depth(w, h, sizeof(Depth) == 2 ? PixelFormat::u16 : PixelFormat::f32, 8);
  std::uniform_real_distribution<float> z(0.0f, 5000.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float v = z(rng);
      const int special = pick(rng);
      if (special < 4) v = 0.0f;
      if (special == 4) v = 500.0f;  // the range ends, inclusive
      if (special == 5) v = 4500.0f;
      if constexpr (sizeof(Depth) == 4) {
        if (special == 6) v = std::numeric_limits<float>::quiet_NaN();
        if (special == 7) v = std::numeric_limits<float>::infinity();
        if (special == 8) v = -300.0f;
        depth.row<float>(y)[x] = v;
      } else {
        depth.row<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(v);
      }
    }
  const PixelFormat cf = Channels == 3 ? PixelFormat::bgr8 : PixelFormat::bgrx8;
  HostImage colour(cw, ch, cf, 7);
  colour.fill_random(rng);
  std::vector<std::uint8_t> table(1u << 18);
  for (auto& t : table) t = static_cast<std::uint8_t>(rng());
  cpu::SegmentTable lut;
  if (with_lut) lut = {table.data(), {2, 2, 2, 12, 6}};
  const parvis::PinholeCamera d{w, h, 365.5f, 365.5f, 0.45f * w, 0.52f * h, 0.09f, -0.27f, 0.09f, 0.0f, 0.0f};
  // With map_x in (-0.7, 0.8), x_c reaches from below 0 to past the colour width.
  const cpu::KinectProjector kinect{map_x.data(), y_c.data(), 52.0f, 1081.37f * 0.1f, 48.5f, cw};
  // The colour camera 52 mm to the side, turned by a few degrees, seeing a window of the depth view:
  // positions fall inside and outside on every side.
  parvis::PinholeCamera c{cw, ch, 150.0f, 151.0f, 47.5f, 30.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  if (model == Model::generic_distorted) {
    c.k1 = 0.18f, c.k2 = -0.41f, c.k3 = 0.2f, c.p1 = 0.003f, c.p2 = -0.002f;
  }
  const float a = 0.05f, ca = std::cos(a), sa = std::sin(a);
  const cpu::GenericProjector generic{d, c, {ca, 0, sa, 0, 1, 0, -sa, 0, ca}, {-52.0f, 3.0f, 1.5f}, 2.5f};
  Outputs scalar(w, h, cf), vector(w, h, cf);
  if (model == Model::kinect) {
    cpu::map_rows<Depth, cpu::KinectProjector, Channels, ColourNow>(
        depth.view(), sample.data(), kinect, d, 500.0f, 4500.0f, cw, colour.view(), lut, scalar.views(), 0, h);
    cpu::map_rows_avx2<Depth, cpu::KinectProjector, cpu::KinectProjector8, Channels, ColourNow>(
        depth.view(), sample.data(), kinect, d, 500.0f, 4500.0f, cw, colour.view(), lut, vector.views(), 0, h);
  } else {
    cpu::map_rows<Depth, cpu::GenericProjector, Channels, ColourNow>(
        depth.view(), sample.data(), generic, d, 500.0f, 4500.0f, cw, colour.view(), lut, scalar.views(), 0, h);
    cpu::map_rows_avx2<Depth, cpu::GenericProjector, cpu::GenericProjector8, Channels, ColourNow>(
        depth.view(), sample.data(), generic, d, 500.0f, 4500.0f, cw, colour.view(), lut, vector.views(), 0, h);
  }
  expect_same_bytes(scalar.undistorted, vector.undistorted, "undistorted");
  expect_same_bytes(scalar.index, vector.index, "index");
  expect_same_bytes(scalar.registered, vector.registered, "registered");
  expect_same_bytes(scalar.cloud, vector.cloud, "cloud");
  expect_same_bytes(scalar.classes, vector.classes, "classes");
  EXPECT_EQ(scalar.position, vector.position);
  for (int y = 0; y < h; ++y) {
    EXPECT_EQ(scalar.rows[y].lo, vector.rows[y].lo) << "row " << y;
    EXPECT_EQ(scalar.rows[y].hi, vector.rows[y].hi) << "row " << y;
  }
  // Both positions and the index must have valid and invalid entries, or the test proves little.
  int valid = 0;
  for (const std::int32_t p : scalar.position) valid += p != cpu::no_position;
  if (model == Model::kinect || w > 100) {  // a 7-pixel-wide view of the generic rig lies inside
    EXPECT_GT(valid, static_cast<int>(n / 4));
    EXPECT_LT(valid, static_cast<int>(n * 3 / 4));
  }
  EXPECT_TRUE(vector.cloud.guard_intact() && vector.registered.guard_intact() && vector.index.guard_intact());
}

TEST(RegistrationAvx2, MatchesScalarMapPass) {
  if (!cpu::cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  for (const int w : {512, 509, 263, 7}) {
    compare<std::uint16_t, 4, false>(w, 23, 1u + static_cast<unsigned>(w), false);
    compare<std::uint16_t, 4, true>(w, 23, 2u + static_cast<unsigned>(w), true);
    compare<float, 3, true>(w, 19, 3u + static_cast<unsigned>(w), true);
    compare<float, 4, false>(w, 19, 4u + static_cast<unsigned>(w), true);
    compare<std::uint16_t, 3, true>(w, 17, 5u + static_cast<unsigned>(w), false);
  }
}

TEST(RegistrationAvx2, GenericModelMatchesScalarMapPass) {
  if (!cpu::cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  for (const Model model : {Model::generic, Model::generic_distorted})
    for (const int w : {512, 509, 263, 7}) {
      const unsigned seed = 11u * static_cast<unsigned>(w) + static_cast<unsigned>(model);
      compare<std::uint16_t, 4, false>(w, 23, seed + 1, false, model);
      compare<std::uint16_t, 4, true>(w, 23, seed + 2, true, model);
      compare<float, 3, true>(w, 19, seed + 3, true, model);
      compare<float, 4, false>(w, 19, seed + 4, true, model);
      compare<std::uint16_t, 3, true>(w, 17, seed + 5, false, model);
    }
}

}  // namespace

#endif
