// registration/<variant>/512x424/<mode>: the Kinect v2 model on a box in front of a wall, colour
// bgrx8 1920x1080; generic_nofilter and generic_distorted_nofilter: the same frame through the
// generic pinhole rig (the Kinect's depth camera, a 1920x1080 colour camera 52 mm beside it, without
// and with lens distortion), whose map pass costs more per pixel (a division by depth, the rigid
// transform, the distortion polynomial). Modes: nofilter; filter (occlusion filter on, the default); fused (filter +
// the LUT class mask in the same pass); separate (filter, then lut_segment on the registered colour as a second
// launch). Variants: both backends; reference = a straightforward single-threaded loop over the same formulas and
// tables that clears the full colour-sized z-buffer every frame, the way libfreenect2's Registration::apply does;
// cpu_1thread = the CPU backend on one pool thread; memcpy of the bytes the outputs hold.
#include <algorithm>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <random>
#include <vector>

#include "support/bench_support.hpp"
#include "parvis/cpu/registration.hpp"
#include "parvis/lut_segment.hpp"
#include "parvis/registration.hpp"

namespace {

using parvis::PixelFormat;

constexpr int dw = 512, dh = 424, cw = 1920, ch = 1080;
// Per depth pixel: u16 depth in; undistorted f32, index s32, colour bgrx8, cloud 3 x f32, class u8 out.
constexpr std::size_t bytes_per_pixel = 2 + 4 + 4 + 4 + 12 + 1;
constexpr std::size_t frame_bytes = bytes_per_pixel * dw * dh;

std::vector<std::uint16_t> scene() {
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(dw) * dh, 3000);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> noise(-15, 15);
  for (int y = 0; y < dh; ++y)
    for (int x = 0; x < dw; ++x) {
      auto& z = depth[static_cast<std::size_t>(y) * dw + x];
      if (x >= 180 && x < 300 && y >= 140 && y < 260) z = 1000;  // the near box
      z = static_cast<std::uint16_t>(z + noise(rng));
      if ((x * 7 + y * 13) % 97 == 0) z = 0;  // scattered holes
    }
  return depth;
}

std::vector<std::uint8_t> colour_frame() {
  std::vector<std::uint8_t> c(static_cast<std::size_t>(cw) * ch * 4);
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> byte(0, 255);
  for (auto& b : c) b = static_cast<std::uint8_t>(byte(rng));
  return c;
}

parvis::Lut ball_lut() {
  parvis::Lut lut;
  lut.add_hsv_class("ball", {{5, 25, 120, 255, 80, 255}});
  lut.add_hsv_class("field", {{35, 85, 60, 255, 40, 255}});
  return lut;
}

enum class Mode { nofilter, filter, fused, separate };
const char* name(Mode m) {
  static constexpr const char* names[] = {"nofilter", "filter", "fused", "separate"};
  const auto i = static_cast<std::size_t>(m);
  return i < std::size(names) ? names[i] : "";
}

// One pool thread: the algorithmic gain over the reference without the second core.
const parvis::Executor& one_thread_executor() {
  static const parvis::Executor ex = parvis::Executor::cpu(1);
  return ex;
}

enum class Model { kinect, generic, generic_distorted };

parvis::CameraModel camera(Model model) {
  const parvis::KinectV2Params kinect = parvis::KinectV2Params::factory_default();
  if (model == Model::kinect) return kinect;
  parvis::GenericRgbdRig rig;
  rig.depth = kinect.depth;
  rig.colour = {cw, ch, 1081.37f, 1081.37f, 959.5f, 539.5f, 0, 0, 0, 0, 0};
  if (model == Model::generic_distorted) {
    rig.colour.k1 = 0.042f, rig.colour.k2 = -0.061f, rig.colour.k3 = 0.011f;
    rig.colour.p1 = 0.0012f, rig.colour.p2 = -0.0007f;
  }
  rig.translation_mm = {-52.0f, 0.0f, 0.0f};
  return rig;
}

void bench_backend(benchmark::State& state, const std::string& backend, Mode mode, Model model = Model::kinect) {
  const auto& ex = backend == "cpu_1thread" ? one_thread_executor() : parvis_bench::executor(backend);
  const auto depth_host = scene();
  const auto colour_host = colour_frame();
  const parvis::Image depth =
      ex.upload({reinterpret_cast<const std::uint8_t*>(depth_host.data()), dw, dh, dw * 2, PixelFormat::u16});
  const parvis::Image colour = ex.upload({colour_host.data(), cw, ch, cw * 4, PixelFormat::bgrx8});
  const parvis::DeviceLut lut(ex, ball_lut());
  parvis::RegistrationOptions options;
  options.occlusion_filter = mode != Mode::nofilter;
  parvis::RegistrationPlan reg(ex, camera(model), options);
  const parvis::Image mask = ex.allocate(dw, dh, PixelFormat::u8);
  parvis_bench::run_kernel(state, ex, frame_bytes, [&] {
    if (mode == Mode::fused) {
      reg.run(depth, colour, lut);
    } else {
      reg.run(depth, colour);
      if (mode == Mode::separate) parvis::lut_segment(ex, reg.registered_colour(), lut, mask);
    }
  });
}

// The reference: tables once, then per frame a full z-buffer clear and two plain loops.
void bench_reference(benchmark::State& state, Mode mode) {
  const parvis::KinectV2Params p = parvis::KinectV2Params::factory_default();
  const auto depth = scene();
  const auto colour = colour_frame();
  const parvis::Lut lut = ball_lut();
  const bool filter = mode != Mode::nofilter, segment = mode == Mode::fused || mode == Mode::separate;
  const std::size_t n = static_cast<std::size_t>(dw) * dh;
  std::vector<std::int32_t> sample(n), y_c(n), index(n);
  std::vector<float> map_x(n), undistorted(n), cloud(3 * n), zbuffer(static_cast<std::size_t>(cw) * ch);
  std::vector<std::uint8_t> registered(4 * n), classes(n);
  parvis::cpu::kinect_tables_rows(p, sample.data(), map_x.data(), y_c.data(), 0, dh);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const auto& c = p.colour;
  const auto& d = p.depth;
  for (auto _ : state) {
    if (filter) std::fill(zbuffer.begin(), zbuffer.end(), inf);
    for (int y = 0; y < dh; ++y)
      for (int x = 0; x < dw; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * dw + x;
        index[i] = -1;
        undistorted[i] = 0.0f;
        cloud[3 * i] = cloud[3 * i + 1] = cloud[3 * i + 2] = nan;
        const std::int32_t s = sample[i];
        if (s < 0) continue;
        const float z = depth[static_cast<std::size_t>(s >> 16) * dw + (s & 0xffff)];
        if (!(z > 0.0f && z >= 500.0f && z <= 4500.0f)) continue;
        undistorted[i] = z;
        cloud[3 * i] = ((static_cast<float>(x) - d.cx) * z) / d.fx;
        cloud[3 * i + 1] = ((static_cast<float>(y) - d.cy) * z) / d.fy;
        cloud[3 * i + 2] = z;
        const float xf = ((map_x[i] + (c.shift_m / z)) * c.fx) + (c.cx + 0.5f);
        const int yc = y_c[i];
        if (yc < 0 || !(xf > -1.0f && xf < static_cast<float>(cw))) continue;
        const int xc = static_cast<int>(xf);
        index[i] = yc * cw + xc;
        if (!filter) continue;
        for (int v = std::max(yc - 1, 0); v <= std::min(yc + 1, ch - 1); ++v)
          for (int u = std::max(xc - 2, 0); u <= std::min(xc + 2, cw - 1); ++u) {
            float& cell = zbuffer[static_cast<std::size_t>(v) * cw + u];
            cell = z < cell ? z : cell;
          }
      }
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t k = index[i];
      bool visible = k >= 0;
      if (visible && filter)
        visible = (undistorted[i] - zbuffer[static_cast<std::size_t>(k)]) / undistorted[i] <= 0.01f;
      std::uint8_t* out = &registered[4 * i];
      if (visible) {
        const std::uint8_t* px = &colour[4 * static_cast<std::size_t>(k)];
        std::copy(px, px + 4, out);
        if (segment) classes[i] = lut.classify(px[0], px[1], px[2]);
      } else {
        std::fill(out, out + 4, 0);
        if (segment) classes[i] = 0;
      }
    }
    benchmark::DoNotOptimize(registered.data());
    benchmark::DoNotOptimize(classes.data());
    benchmark::DoNotOptimize(cloud.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * frame_bytes));
}

const bool registered = [] {
  const std::string size = "/512x424/";
  for (const Mode mode : {Mode::nofilter, Mode::filter, Mode::fused, Mode::separate}) {
    for (const auto& backend : parvis_bench::backends())
      parvis_bench::add("registration/" + backend + size + name(mode),
                        [backend, mode](benchmark::State& s) { bench_backend(s, backend, mode); });
    if (parvis_bench::backends().front() == "cpu")
      parvis_bench::add("registration/cpu_1thread" + size + name(mode),
                        [mode](benchmark::State& s) { bench_backend(s, "cpu_1thread", mode); });
    if (mode != Mode::separate)
      parvis_bench::add("registration/reference" + size + name(mode),
                        [mode](benchmark::State& s) { bench_reference(s, mode); });
  }
  for (const auto& [model, label] : {std::pair{Model::generic, "generic_nofilter"},
                                     std::pair{Model::generic_distorted, "generic_distorted_nofilter"}}) {
    std::vector<std::string> variants = parvis_bench::backends();
    if (variants.front() == "cpu") variants.push_back("cpu_1thread");
    for (const auto& backend : variants)
      parvis_bench::add("registration/" + backend + size + label, [backend, model = model](benchmark::State& s) {
        bench_backend(s, backend, Mode::nofilter, model);
      });
  }
  parvis_bench::add_memcpy("registration/memcpy" + size + "outputs", frame_bytes);
  return true;
}();

}  // namespace
