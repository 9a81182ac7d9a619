// Self-test of registration_oracle.hpp against properties that follow from SPEC 1 by hand.
// Usage: registration_oracle_selftest <path to kinect_v2_device_a.txt>
// Build: g++ -std=c++17 -O2 -Wall -Wextra -Wpedantic -ffp-contract=off registration_oracle_selftest.cpp
#include "registration_oracle.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace parvis_oracle;

static int g_failures = 0;
#define CHECK(cond)                                               \
  do {                                                            \
    if (!(cond)) {                                                \
      ++g_failures;                                               \
      std::printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond); \
    }                                                             \
  } while (0)

constexpr int DW = kKinectDepthW, DH = kKinectDepthH, CW = kKinectColourW, CH = kKinectColourH;

// Colour whose bytes spell the pixel's own index, so registered colour can be checked against the
// colour index without knowing where it came from.
static std::vector<uint8_t> index_colour(int w, int h, int bpp) {
  std::vector<uint8_t> c(static_cast<size_t>(w) * h * bpp);
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
    for (int k = 0; k < bpp; ++k) c[i * bpp + k] = k < 3 ? uint8_t(i >> (8 * k)) : uint8_t(0x5A);
  return c;
}

static int32_t decode(const RegistrationRef& r, size_t i, int bpp) {
  const uint8_t* p = &r.registered[i * bpp];
  return int32_t(p[0]) | (int32_t(p[1]) << 8) | (int32_t(p[2]) << 16);
}

static bool all_zero(const RegistrationRef& r, size_t i, int bpp) {
  for (int k = 0; k < bpp; ++k)
    if (r.registered[i * bpp + k] != 0) return false;
  return true;
}

// Invariants every result must satisfy, whatever the scene.
static void check_consistency(const RegistrationRef& r, int dw, int dh, int bpp, bool filter) {
  for (size_t i = 0; i < static_cast<size_t>(dw) * dh; ++i) {
    const float z = r.undistorted[i];
    const int32_t idx = r.colour_index[i];
    if (z == 0.0f) {
      CHECK(idx == -1);
      CHECK(std::isnan(r.cloud[3 * i]) && std::isnan(r.cloud[3 * i + 1]) && std::isnan(r.cloud[3 * i + 2]));
    } else {
      CHECK(r.cloud[3 * i + 2] == z);
    }
    if (!filter) CHECK(r.occluded[i] == 0);
    if (idx < 0) CHECK(r.occluded[i] == 0);
    if (idx < 0 || r.occluded[i]) {
      CHECK(all_zero(r, i, bpp));
    } else {
      CHECK(decode(r, i, bpp) == idx);
      CHECK(r.zbuffer[static_cast<size_t>(idx)] <= z);  // a pixel writes its own cell
    }
  }
}

static std::string read_file(const char* path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

static void test_parse(const std::string& text, const KinectParamsRef& p) {
  CHECK(p.depth.fx == 368.147f && p.depth.fy == 368.147f);
  CHECK(p.depth.cx == 264.317f && p.depth.cy == 208.964f);
  CHECK(p.depth.k1 == 0.0807732f && p.depth.k2 == -0.27181f && p.depth.k3 == 0.103199f);
  CHECK(p.depth.p1 == 0.0f && p.depth.p2 == 0.0f);
  CHECK(p.colour.fx == 1081.37f && p.colour.cx == 959.5f && p.colour.cy == 539.5f);
  CHECK(p.colour.shift_d == 863.0f && p.colour.shift_m == 52.0f);
  CHECK(p.colour.mx_x3y0 == 0.000433573f && p.colour.mx_x1y0 == 0.633183f);
  CHECK(p.colour.mx_x0y0 == 0.17028f && p.colour.my_x0y1 == 0.632964f);
  CHECK(p.colour.my_x0y0 == -0.000370404f && p.colour.my_x2y0 == -0.0002469f);

  bool threw = false;  // a missing field must throw
  const size_t at = text.find("color.my_x1y1");
  try {
    parse_kinect_params(text.substr(0, at) + text.substr(text.find('\n', at) + 1));
  } catch (const std::runtime_error&) {
    threw = true;
  }
  CHECK(threw);
  threw = false;  // so must an unparsable value
  try {
    parse_kinect_params(text + "ir.fx 3x8\n");
  } catch (const std::runtime_error&) {
    threw = true;
  }
  CHECK(threw);
}

// Flat wall at 2000 mm: every pixel with a sample measures 2000, nothing is occluded.
static void test_flat_wall(const KinectParamsRef& p) {
  const std::vector<float> raw(DW * DH, 2000.0f);
  for (int bpp : {3, 4}) {
    const auto colour = index_colour(CW, CH, bpp);
    const RegistrationRef r = register_kinect(p, raw.data(), colour.data(), bpp, 500.0f, 4500.0f, true);
    check_consistency(r, DW, DH, bpp, true);
    int measured = 0, coloured = 0, occluded = 0;
    for (int y = 0; y < DH; ++y) {
      int last_xc = -1;
      for (int x = 0; x < DW; ++x) {
        const size_t i = size_t(y) * DW + x;
        int sx, sy;
        const bool has = detail::depth_sample(p.depth, x, y, DW, DH, sx, sy);
        CHECK(r.undistorted[i] == (has ? 2000.0f : 0.0f));
        measured += has;
        coloured += r.colour_index[i] >= 0;
        occluded += r.occluded[i];
        if (r.colour_index[i] >= 0) {  // the polynomial is increasing in x along a row
          const int xc = r.colour_index[i] % CW;
          CHECK(xc >= last_xc);
          last_xc = xc;
        }
      }
    }
    CHECK(measured > DW * DH * 9 / 10);
    CHECK(coloured > measured / 2);
    CHECK(occluded == 0);
    for (float zb : r.zbuffer) CHECK(std::isinf(zb) || zb == 2000.0f);

    // Centre pixel: sampled, and its point is ((x-cx)*z)/fx etc. (checked in double too).
    const int x = 256, y = 212;
    const size_t i = size_t(y) * DW + x;
    CHECK(r.undistorted[i] == 2000.0f);
    CHECK(r.cloud[3 * i] == ((256.0f - p.depth.cx) * 2000.0f) / p.depth.fx);
    CHECK(r.cloud[3 * i + 1] == ((212.0f - p.depth.cy) * 2000.0f) / p.depth.fy);
    CHECK(r.cloud[3 * i + 2] == 2000.0f);
    const double X = (256.0 - double(p.depth.cx)) * 2000.0 / double(p.depth.fx);
    CHECK(std::fabs(r.cloud[3 * i] - X) <= 1e-5 * std::fabs(X));

    // Colour position against an independent double evaluation, within +-1 in x_c and y_c.
    int far_off = 0;
    for (size_t j = 0; j < size_t(DW) * DH; ++j) {
      if (r.colour_index[j] < 0) continue;
      const double a = ((j % DW) - double(p.depth.cx)) * 0.01, b = ((j / DW) - double(p.depth.cy)) * 0.01;
      const KinectColourRef& c = p.colour;
      const double wx = c.mx_x3y0 * a * a * a + c.mx_x0y3 * b * b * b + c.mx_x2y1 * a * a * b + c.mx_x1y2 * a * b * b +
                        c.mx_x2y0 * a * a + c.mx_x0y2 * b * b + c.mx_x1y1 * a * b + c.mx_x1y0 * a + c.mx_x0y1 * b +
                        c.mx_x0y0;
      const double wy = c.my_x3y0 * a * a * a + c.my_x0y3 * b * b * b + c.my_x2y1 * a * a * b + c.my_x1y2 * a * b * b +
                        c.my_x2y0 * a * a + c.my_x0y2 * b * b + c.my_x1y1 * a * b + c.my_x1y0 * a + c.my_x0y1 * b +
                        c.my_x0y0;
      const double xc = (wx / (c.fx * 0.002199) - c.shift_m / c.shift_d + c.shift_m / 2000.0) * c.fx + c.cx + 0.5;
      const double yc = wy / 0.002199 + c.cy + 0.5;
      far_off += std::fabs(std::floor(xc) - r.colour_index[j] % CW) > 1 ||
                 std::fabs(std::floor(yc) - r.colour_index[j] / CW) > 1;
    }
    CHECK(far_off == 0);
    std::printf("flat wall bpp %d: %d measured, %d with colour, %d occluded\n", bpp, measured, coloured, occluded);
  }
}

// No-measurement values, and the inclusive range ends.
static void test_invalid_depth(const KinectParamsRef& p) {
  const auto colour = index_colour(CW, CH, 3);
  for (float bad : {0.0f, -5.0f, NAN, INFINITY, -INFINITY, 499.9f, 4500.5f}) {
    const std::vector<float> raw(DW * DH, bad);
    const RegistrationRef r = register_kinect(p, raw.data(), colour.data(), 3, 500.0f, 4500.0f, true);
    check_consistency(r, DW, DH, 3, true);
    for (size_t i = 0; i < size_t(DW) * DH; ++i) {
      CHECK(r.undistorted[i] == 0.0f);
      CHECK(r.colour_index[i] == -1);
    }
    for (float zb : r.zbuffer) CHECK(std::isinf(zb) && zb > 0);
  }
  // A custom range excludes a wall outside it.
  const std::vector<float> wall(DW * DH, 2000.0f);
  const RegistrationRef none = register_kinect(p, wall.data(), colour.data(), 3, 1000.0f, 1500.0f, true);
  for (float z : none.undistorted) CHECK(z == 0.0f);

  // Mixed frame: each output pixel measures iff its own raw sample is a measurement.
  const float values[] = {0.0f, 500.0f, NAN, 1234.5f, INFINITY, -7.0f, 4500.0f, -INFINITY, 4500.01f, 499.99f, 3000.0f};
  const int nv = sizeof(values) / sizeof(values[0]);
  std::vector<float> raw(DW * DH);
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = values[(i * 7 + i / DW) % nv];
  const RegistrationRef r = register_kinect(p, raw.data(), colour.data(), 3, 500.0f, 4500.0f, true);
  check_consistency(r, DW, DH, 3, true);
  int measured = 0;
  for (int y = 0; y < DH; ++y)
    for (int x = 0; x < DW; ++x) {
      int sx, sy;
      float want = 0.0f;
      if (detail::depth_sample(p.depth, x, y, DW, DH, sx, sy)) {
        const float z = raw[size_t(sy) * DW + sx];
        if (z == 500.0f || z == 1234.5f || z == 4500.0f || z == 3000.0f) want = z;
      }
      CHECK(r.undistorted[size_t(y) * DW + x] == want);
      measured += want != 0.0f;
    }
  CHECK(measured > 0);
  std::printf("mixed invalid frame: %d measured\n", measured);
}

// Box at 800 mm in front of a wall at 3000 mm: the colour camera (shift_m > 0) sees the box
// shifted right against the wall, so wall pixels just right of the box are hidden.
static void test_box(const KinectParamsRef& p) {
  std::vector<float> raw(DW * DH, 3000.0f);
  for (int y = 150; y < 250; ++y)
    for (int x = 200; x < 300; ++x) raw[size_t(y) * DW + x] = 800.0f;
  const auto colour = index_colour(CW, CH, 3);
  const RegistrationRef on = register_kinect(p, raw.data(), colour.data(), 3, 500.0f, 4500.0f, true);
  const RegistrationRef off = register_kinect(p, raw.data(), colour.data(), 3, 500.0f, 4500.0f, false);
  check_consistency(on, DW, DH, 3, true);
  check_consistency(off, DW, DH, 3, false);
  CHECK(on.colour_index == off.colour_index);  // the index does not depend on the filter
  CHECK(on.zbuffer == off.zbuffer);
  int occluded = 0, box = 0;
  for (int y = 0; y < DH; ++y)
    for (int x = 0; x < DW; ++x) {
      const size_t i = size_t(y) * DW + x;
      box += on.undistorted[i] == 800.0f;
      if (on.undistorted[i] == 800.0f) CHECK(on.occluded[i] == 0);  // nothing is nearer
      if (!on.occluded[i]) continue;
      ++occluded;
      CHECK(on.undistorted[i] == 3000.0f);
      bool box_to_left = false;
      for (int dx = 1; dx <= 25 && x - dx >= 0; ++dx) box_to_left |= on.undistorted[i - dx] == 800.0f;
      CHECK(box_to_left);
    }
  int occluded_off = 0;
  for (uint8_t o : off.occluded) occluded_off += o;
  CHECK(box > 9000);
  CHECK(occluded > 100);
  CHECK(occluded_off == 0);
  std::printf("box: %d box pixels, %d wall pixels occluded with the filter, %d without\n", box, occluded, occluded_off);
}

// Hand-made factory parameters whose colour position is linear: x_c ~ (x-256)*4.547 + 960,
// y_c ~ (y-212)*4.547 + 540. x_c leaves [0, 1920) on row 212 where y_c*W_c + x_c would still be
// inside the image (libfreenect2's wrap): those pixels must have no colour.
static void test_each_coordinate_checked(void) {
  KinectParamsRef p{};
  p.depth = PinholeRef{100.0f, 100.0f, 256.0f, 212.0f, 0, 0, 0, 0, 0};
  p.colour.fx = 1000.0f;
  p.colour.cx = 959.5f;
  p.colour.cy = 539.5f;
  p.colour.shift_d = 1.0f;
  p.colour.shift_m = 0.0f;
  p.colour.mx_x1y0 = 1.0f;
  p.colour.my_x0y1 = 1.0f;
  const std::vector<float> raw(DW * DH, 2000.0f);
  const auto colour = index_colour(CW, CH, 3);
  const RegistrationRef r = register_kinect(p, raw.data(), colour.data(), 3, 500.0f, 4500.0f, true);
  check_consistency(r, DW, DH, 3, true);
  const double s = 0.01 / (1000.0 * 0.002199) * 1000.0;  // colour pixels per depth pixel
  for (float z : r.undistorted) CHECK(z == 2000.0f);     // no distortion: every pixel samples itself
  for (int x = 0; x < DW; ++x) {
    const int32_t idx = r.colour_index[size_t(212) * DW + x];
    if (x <= 40 || x >= 470) CHECK(idx == -1);
    if (x >= 50 && x <= 460) {
      CHECK(idx / CW == 540);
      CHECK(std::fabs(idx % CW - ((x - 256) * s + 960.0)) <= 1.0);
    }
  }
  for (int y = 0; y < DH; ++y) {
    const int32_t idx = r.colour_index[size_t(y) * DW + 256];
    if (y <= 212 - 125 || y >= 212 + 125) CHECK(idx == -1);
    if (y >= 212 - 110 && y <= 212 + 110) {
      CHECK(idx % CW == 960);
      CHECK(std::fabs(idx / CW - ((y - 212) * s + 540.0)) <= 1.0);
    }
  }
  std::printf("per-coordinate validity: done\n");
}

static void test_generic(void) {
  const int W = 512, H = 424;
  const float K[9] = {366.9f, 0, 243.0f, 0, 364.8f, 207.7f, 0, 0, 1};
  const float dist0[5] = {0, 0, 0, 0, 0};
  const float I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const float t0[3] = {0, 0, 0};
  const auto colour = index_colour(W, H, 3);

  // Identity rig: every pixel samples itself and lands on itself, whatever its depth.
  std::vector<float> raw(W * H);
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = 600.0f + float((i * 37 + (i / W) * 11) % 3800);
  const GenericRigRef rig = make_rig(K, dist0, K, dist0, I, t0);
  for (bool filter : {false, true}) {
    const RegistrationRef r = register_generic(rig, W, H, raw.data(), colour.data(), W, H, 3, 500.0f, 4500.0f, filter);
    check_consistency(r, W, H, 3, filter);
    int wrong = 0;
    for (size_t i = 0; i < raw.size(); ++i) {
      CHECK(r.undistorted[i] == raw[i]);
      wrong += r.colour_index[i] != int32_t(i);
    }
    CHECK(wrong == 0);
  }
  const std::vector<float> wall(W * H, 2000.0f);
  {  // a flat wall is never occluded, and the cloud is ((x-cx)*z)/fx
    const RegistrationRef r = register_generic(rig, W, H, wall.data(), colour.data(), W, H, 3, 500.0f, 4500.0f, true);
    int occ = 0;
    for (uint8_t o : r.occluded) occ += o;
    CHECK(occ == 0);
    const size_t i = size_t(100) * W + 400;
    CHECK(r.cloud[3 * i] == ((400.0f - 243.0f) * 2000.0f) / 366.9f);
    CHECK(r.cloud[3 * i + 1] == ((100.0f - 207.7f) * 2000.0f) / 364.8f);
  }
  {  // translation of exactly 10 colour pixels at 2000 mm: x_c = x + 10, and no wrap at the edge
    const float t[3] = {10.0f * 2000.0f / 366.9f, 0, 0};
    const RegistrationRef r = register_generic(make_rig(K, dist0, K, dist0, I, t), W, H, wall.data(), colour.data(), W,
                                               H, 3, 500.0f, 4500.0f, true);
    check_consistency(r, W, H, 3, true);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const int32_t idx = r.colour_index[size_t(y) * W + x];
        CHECK(idx == (x + 10 < W ? y * W + x + 10 : -1));
      }
  }
  for (float tz : {-2000.0f, -3000.0f}) {  // P'_z <= 0: measured, in the cloud, but no colour
    const float t[3] = {0, 0, tz};
    const RegistrationRef r = register_generic(make_rig(K, dist0, K, dist0, I, t), W, H, wall.data(), colour.data(), W,
                                               H, 3, 500.0f, 4500.0f, true);
    check_consistency(r, W, H, 3, true);
    for (size_t i = 0; i < wall.size(); ++i) {
      CHECK(r.undistorted[i] == 2000.0f);
      CHECK(r.colour_index[i] == -1);
    }
  }
  {  // depthShift is added before the measurement test
    GenericRigRef shifted = rig;
    shifted.depth_shift_mm = -1600.0f;
    RegistrationRef r = register_generic(shifted, W, H, wall.data(), colour.data(), W, H, 3, 500.0f, 4500.0f, true);
    for (float z : r.undistorted) CHECK(z == 0.0f);
    shifted.depth_shift_mm = 100.0f;
    r = register_generic(shifted, W, H, wall.data(), colour.data(), W, H, 3, 500.0f, 4500.0f, true);
    for (size_t i = 0; i < wall.size(); ++i) CHECK(r.undistorted[i] == 2100.0f && r.cloud[3 * i + 2] == 2100.0f);
  }
  {  // occlusion window and threshold, on the identity rig: near pixels over a 3000 mm wall
    std::vector<float> scene(W * H, 3000.0f);
    scene[size_t(200) * W + 100] = 1000.0f;  // hides its 5x3 neighbourhood
    scene[0] = 1000.0f;                      // corner: the window is clipped, not wrapped
    scene[size_t(100) * W + 300] = 2970.0f;  // (3000-2970)/3000 == 0.01f exactly: kept
    scene[size_t(300) * W + 300] = 2969.0f;  // just over 1 %: neighbours occluded
    const RegistrationRef r = register_generic(rig, W, H, scene.data(), colour.data(), W, H, 3, 500.0f, 4500.0f, true);
    check_consistency(r, W, H, 3, true);
    auto in_window = [](int x, int y, int cx, int cy) {
      return (x != cx || y != cy) && x >= cx - 2 && x <= cx + 2 && y >= cy - 1 && y <= cy + 1;
    };
    int occ = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const bool want = in_window(x, y, 100, 200) || in_window(x, y, 0, 0) || in_window(x, y, 300, 300);
        CHECK(r.occluded[size_t(y) * W + x] == (want ? 1 : 0));
        occ += r.occluded[size_t(y) * W + x];
      }
    CHECK(occ == 14 + 5 + 14);
    CHECK(r.zbuffer[size_t(199) * W + 98] == 1000.0f && r.zbuffer[size_t(199) * W + 97] == 3000.0f);
  }
  std::printf("generic rig: done\n");
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::printf("usage: %s kinect_v2_device_a.txt\n", argv[0]);
    return 2;
  }
  const std::string text = read_file(argv[1]);
  const KinectParamsRef p = parse_kinect_params(text);
  test_parse(text, p);
  test_flat_wall(p);
  test_invalid_depth(p);
  test_box(p);
  test_each_coordinate_checked();
  test_generic();
  std::printf(g_failures ? "FAILED: %d checks\n" : "all checks passed\n", g_failures);
  return g_failures ? 1 : 0;
}
