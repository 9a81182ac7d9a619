// Registration on the CPU backend: the per-pixel tables, then per frame the map pass and the
// z-buffer bands of parvis/cpu/registration.hpp, each a task that holds the plan.
#include <limits>

#include "kernels/registration_state.hpp"
#include "parvis/error.hpp"
#include "runtime/launch.hpp"

namespace parvis::detail {

namespace {

// Colour rows per z-buffer band: small enough that a band's buffer (rows x 1920 floats) stays in
// cache from clearing to resolving, large enough that few depth rows are scanned by two bands (a
// Kinect v2 depth row spans ~15 colour rows).
constexpr int zbuffer_band_rows = 32;
constexpr int band_slot_rows = zbuffer_band_rows + 2 * cpu::occlusion_pad_rows;

template <typename T>
T* host_array(const Image& image) {
  return reinterpret_cast<T*>(cpu_view(image).data);
}

void fill_infinity(const HostView& view) {
  for (int y = 0; y < view.height; ++y) {
    float* row = view.row_as<float>(y);
    for (int x = 0; x < view.width; ++x) row[x] = std::numeric_limits<float>::infinity();
  }
}

// Pass 1 with one model's projector: the AVX2 body where the CPU has it, else the scalar one.
template <typename Depth, typename Projector, typename Projector8, int Channels, bool ColourNow>
void map_rows_with(const Projector& project, const PinholeCamera& d, const ConstHostView& depth,
                   const std::int32_t* sample, float z_min, float z_max, int cw, const ConstHostView& colour,
                   const cpu::SegmentTable& lut, const cpu::RegistrationViews& out, int y0, int y1) {
#if PARVIS_REGISTRATION_AVX2
  if (cpu::cpu_has_avx2()) {
    cpu::map_rows_avx2<Depth, Projector, Projector8, Channels, ColourNow>(depth, sample, project, d, z_min, z_max, cw,
                                                                          colour, lut, out, y0, y1);
    return;
  }
#endif
  cpu::map_rows<Depth, Projector, Channels, ColourNow>(depth, sample, project, d, z_min, z_max, cw, colour, lut, out,
                                                       y0, y1);
}

// Pass 1 for the model, depth type and channel count at hand.
template <typename Depth, int Channels, bool ColourNow>
void map_rows(const CameraModel& model, const ConstHostView& depth, const std::int32_t* sample, const float* map_x,
              const std::int32_t* y_c, float z_min, float z_max, const ConstHostView& colour,
              const cpu::SegmentTable& lut, const cpu::RegistrationViews& out, int y0, int y1) {
  const int cw = model.colour_width();
  if (const auto* k = model.kinect_v2()) {
    const cpu::KinectProjector project{map_x, y_c, k->colour.shift_m, k->colour.fx, k->colour.cx + 0.5f, cw};
    map_rows_with<Depth, cpu::KinectProjector, cpu::KinectProjector8, Channels, ColourNow>(
        project, k->depth, depth, sample, z_min, z_max, cw, colour, lut, out, y0, y1);
  } else {
    const auto* g = model.generic();
    cpu::GenericProjector project{g->depth, g->colour, {}, {}, g->depth_shift_mm};
    for (int i = 0; i < 9; ++i) project.r[i] = g->rotation[static_cast<std::size_t>(i)];
    for (int i = 0; i < 3; ++i) project.t[i] = g->translation_mm[static_cast<std::size_t>(i)];
    map_rows_with<Depth, cpu::GenericProjector, cpu::GenericProjector8, Channels, ColourNow>(
        project, g->depth, depth, sample, z_min, z_max, cw, colour, lut, out, y0, y1);
  }
}

template <int Channels, bool ColourNow>
void map_rows_any_depth(const CameraModel& model, const ConstHostView& depth, const std::int32_t* sample,
                        const float* map_x, const std::int32_t* y_c, float z_min, float z_max,
                        const ConstHostView& colour, const cpu::SegmentTable& lut, const cpu::RegistrationViews& out,
                        int y0, int y1) {
  if (depth.format == PixelFormat::u16)
    map_rows<std::uint16_t, Channels, ColourNow>(model, depth, sample, map_x, y_c, z_min, z_max, colour, lut, out, y0,
                                                 y1);
  else
    map_rows<float, Channels, ColourNow>(model, depth, sample, map_x, y_c, z_min, z_max, colour, lut, out, y0, y1);
}

}  // namespace

void build_tables_on_cpu(CpuBackend& cpu, const std::shared_ptr<RegistrationState>& state) {
  RegistrationState& p = *state;
  const Executor& ex = p.ex;
  if (p.keep_zbuffer) fill_infinity(cpu_view(p.zbuffer));
  // One slot per pool thread: zbuffer_band's rows (z-buffer output) or occlusion_band's padded
  // rows (filter only, kept +inf between bands, so filled once here).
  const bool bands = p.options.occlusion_filter || p.options.zbuffer_output;
  p.band_scratch = ex.allocate(bands ? p.cw + 2 * cpu::occlusion_pad_columns : 0,
                               bands ? band_slot_rows * cpu.threads() : 0, PixelFormat::f32);
  fill_infinity(cpu_view(p.band_scratch));
  std::int32_t* sample = host_array<std::int32_t>(p.sample);
  const int dh = p.dh;
  if (const auto* kinect = p.model.kinect_v2()) {
    float* map_x = host_array<float>(p.map_x);
    std::int32_t* y_c = host_array<std::int32_t>(p.y_c);
    cpu.submit("registration_tables", Hold(state), [&cpu, params = kinect, sample, map_x, y_c, dh] {
      cpu.parallel_rows(dh, [&](int y0, int y1) { cpu::kinect_tables_rows(*params, sample, map_x, y_c, y0, y1); });
    });
  } else {
    cpu.submit("registration_tables", Hold(state), [&cpu, depth = &p.model.generic()->depth, sample, dh] {
      cpu.parallel_rows(dh, [&](int y0, int y1) { cpu::generic_tables_rows(*depth, sample, y0, y1); });
    });
  }
  cpu.finish();
}

void register_on_cpu(CpuBackend& cpu, const std::shared_ptr<RegistrationState>& state, const RegistrationFrame& frame) {
  const RegistrationState& p = *state;
  const bool filter = p.options.occlusion_filter;
  const int channels = static_cast<int>(bytes_per_pixel(p.options.colour_format));
  const float z_min = p.options.min_depth_mm, z_max = p.options.max_depth_mm;
  cpu::SegmentTable lut;
  if (!frame.table.empty()) {
    lut.table = cpu_view(frame.table).data;
    lut.shifts = frame.shifts;
  }
  const cpu::RegistrationViews out{cpu_view(p.undistorted),          cpu_view(p.index),
                                   cpu_view(p.registered),           cpu_view(p.cloud),
                                   cpu_view(p.class_mask),           host_array<std::int32_t>(p.position[0]),
                                   host_array<cpu::RowSpan>(p.spans)};
  const ConstHostView in_depth = as_const(cpu_view(frame.depth));
  const ConstHostView in_colour = as_const(cpu_view(frame.colour));
  const std::int32_t* sample = host_array<std::int32_t>(p.sample);
  const float* map_x = p.model.is_kinect_v2() ? host_array<float>(p.map_x) : nullptr;
  const std::int32_t* y_c = p.model.is_kinect_v2() ? host_array<std::int32_t>(p.y_c) : nullptr;
  const CameraModel* model = &p.model;
  const int dh = p.dh;
  using MapFn =
      void (*)(const CameraModel&, const ConstHostView&, const std::int32_t*, const float*, const std::int32_t*, float,
               float, const ConstHostView&, const cpu::SegmentTable&, const cpu::RegistrationViews&, int, int);
  const MapFn map = filter ? (channels == 3 ? &map_rows_any_depth<3, false> : &map_rows_any_depth<4, false>)
                           : (channels == 3 ? &map_rows_any_depth<3, true> : &map_rows_any_depth<4, true>);
  const Hold hold(state, frame.depth, frame.colour, frame.table);
  cpu.submit("registration_map", hold,
             [&cpu, map, model, in_depth, in_colour, sample, map_x, y_c, z_min, z_max, lut, out, dh] {
               cpu.parallel_rows(dh, [&](int y0, int y1) {
                 map(*model, in_depth, sample, map_x, y_c, z_min, z_max, in_colour, lut, out, y0, y1);
               });
             });
  if (!filter && !p.keep_zbuffer) return;
  const HostView zbuffer = p.keep_zbuffer ? cpu_view(p.zbuffer) : HostView{};
  const HostView scratch = cpu_view(p.band_scratch);
  const int ch = p.ch, bands = (p.ch + zbuffer_band_rows - 1) / zbuffer_band_rows;
  cpu.submit("registration_zbuffer", hold, [&cpu, zbuffer, scratch, filter, in_colour, lut, out, ch, bands, channels] {
    cpu.parallel_chunks(ch, bands, [&](int, int r0, int r1) {
      // The pool thread's own slot of band rows; a band runs on one thread from start to end.
      const int slot = CpuBackend::thread_slot();
      if (slot < 0 || (slot + 1) * band_slot_rows > scratch.height)
        throw_error("RegistrationPlan::run: internal: pool thread slot " + std::to_string(slot) +
                    " has no z-buffer band buffer");
      HostView mine = scratch;
      mine.data = scratch.row(slot * band_slot_rows);
      mine.height = band_slot_rows;
      if (!zbuffer.data) {
        if (channels == 3)
          cpu::occlusion_band<3>(out.position, out.rows, mine, in_colour, lut, out, r0, r1);
        else
          cpu::occlusion_band<4>(out.position, out.rows, mine, in_colour, lut, out, r0, r1);
        return;
      }
      mine.width = zbuffer.width;
      if (channels == 3)
        cpu::zbuffer_band<3>(out.position, out.rows, mine, filter, zbuffer, in_colour, lut, out, r0, r1);
      else
        cpu::zbuffer_band<4>(out.position, out.rows, mine, filter, zbuffer, in_colour, lut, out, r0, r1);
    });
  });
}

}  // namespace parvis::detail
