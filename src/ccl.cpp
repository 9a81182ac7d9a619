// Launcher of connected component labelling: validates, then runs the CPU body
// (parvis/cpu/ccl.hpp) or kernels/ccl.cl; compaction goes through the shared dense numbering.
#include "parvis/ccl.hpp"

#include <algorithm>

#include "backend_impl.hpp"
#include "cpu/cpu_backend.hpp"
#include "label_numbering.hpp"
#include "parvis/cpu/ccl.hpp"
#include "parvis/error.hpp"
#ifdef PARVIS_WITH_OPENCL
#include "opencl/opencl_backend.hpp"
#endif

namespace parvis {

using detail::require;

namespace detail {

// Everything one labelling needs, shared with the asynchronous CPU task that uses it.
struct CclPlan {
  CclPlan(const Executor& ex, int w, int h, CclOptions o) : executor(ex), width(w), height(h), options(o) {}
  Executor executor;
  int width, height;
  CclOptions options;
  cpu::CclScratch scratch;                        // CPU backend
  Image parent;                                   // OpenCL backend: union-find over column-major indices
  std::unique_ptr<LabelNumberingPlan> numbering;  // compact labels only
};

}  // namespace detail

namespace {

constexpr const char* kLabel = "ConnectedComponents::label";

// More stripes than threads, so that one heavy stripe does not leave the other threads idle; the
// sequential border merge costs one look per row and border.
int stripe_count(int threads, int width) {
  return std::max(1, std::min(width, 4 * threads));
}

}  // namespace

ConnectedComponents::ConnectedComponents(const Executor& executor, int width, int height, CclOptions options) {
  const char* fn = "ConnectedComponents";
  require(width >= 0 && height >= 0, fn, "size",
          "must be non-negative, got " + std::to_string(width) + "x" + std::to_string(height));
  require(static_cast<long long>(width) * height < 2147483647LL, fn, "size",
          "must have width * height < 2^31 - 1, got " + std::to_string(width) + "x" + std::to_string(height));
  require(options.connectivity == Connectivity::four || options.connectivity == Connectivity::eight, fn,
          "options.connectivity", "must be four or eight");
  require(options.numbering == LabelNumbering::canonical || options.numbering == LabelNumbering::compact, fn,
          "options.numbering", "must be canonical or compact");
  plan_ = std::make_shared<detail::CclPlan>(executor, width, height, options);
  if (executor.backend() == Backend::cpu) {
    plan_->scratch.resize(width, height, stripe_count(detail::cpu_backend(executor).threads(), width));
  } else {
    plan_->parent = executor.allocate(height, width, PixelFormat::s32);
  }
  if (options.numbering == LabelNumbering::compact)
    plan_->numbering = std::make_unique<detail::LabelNumberingPlan>(executor, width, height);
}

ConnectedComponents::~ConnectedComponents() = default;
ConnectedComponents::ConnectedComponents(ConnectedComponents&&) noexcept = default;
ConnectedComponents& ConnectedComponents::operator=(ConnectedComponents&&) noexcept = default;

int ConnectedComponents::width() const {
  return plan_->width;
}
int ConnectedComponents::height() const {
  return plan_->height;
}
const CclOptions& ConnectedComponents::options() const {
  return plan_->options;
}

void ConnectedComponents::label(const Image& mask, const Image& labels) {
  const Executor& executor = plan_->executor;
  auto& backend = executor.impl();
  detail::require_image(backend, mask, PixelFormat::u8, kLabel, "mask");
  detail::require_image(backend, labels, PixelFormat::s32, kLabel, "labels");
  require(mask.width() == plan_->width && mask.height() == plan_->height, kLabel, "mask",
          "is " + std::to_string(mask.width()) + "x" + std::to_string(mask.height()) + " but the plan is for " +
              std::to_string(plan_->width) + "x" + std::to_string(plan_->height));
  detail::require_same_size(mask, labels, kLabel, "mask", "labels");
  if (mask.empty()) return;
  const bool eight = plan_->options.connectivity == Connectivity::eight;
  const bool compact = plan_->options.numbering == LabelNumbering::compact;

  if (executor.backend() == Backend::cpu) {
    auto& cpu = detail::cpu_backend(executor);
    const ConstHostView in = as_const(detail::cpu_view(mask));
    const HostView out = detail::cpu_view(labels);
    cpu.submit("ccl", [&cpu, plan = plan_, in, out, eight, compact, mask, labels] {
      cpu::CclScratch& sc = plan->scratch;
      cpu.parallel_chunks(sc.stripes, sc.stripes, [&](int s, int, int) { cpu::ccl_label_stripe(in, sc, s, eight); });
      for (int s = 1; s < sc.stripes; ++s) cpu::ccl_merge_border(sc, s, eight);
      cpu::ccl_flatten_stripe_roots(sc);
      cpu.parallel_chunks(sc.stripes, sc.stripes, [&](int s, int, int) { cpu::ccl_write_stripe(sc, s, out); });
      if (compact) {
        plan->numbering->number_on_cpu(cpu, as_const(out));
        const cpu::LabelNumbering& n = plan->numbering->numbering();
        cpu.parallel_rows(out.height, [&](int y0, int y1) { cpu::number_compact_rows(out, n, y0, y1); });
      }
    });
    return;
  }
#ifdef PARVIS_WITH_OPENCL
  auto& cl = detail::opencl_backend(executor);
  const int width = plan_->width, height = plan_->height;
  const std::string variant = eight ? "-DEIGHT=1" : "-DEIGHT=0";
  const cl::Buffer& parent = detail::cl_buffer(plan_->parent);
  const cl::NDRange columns(detail::round_up(static_cast<std::size_t>(width), 64));
  const cl::NDRange pixels(detail::round_up(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 256));
  const cl::NDRange image(detail::round_up(static_cast<std::size_t>(width), 64), static_cast<std::size_t>(height));
  cl.launch("ccl_init", "ccl", variant, "ccl_init", columns, cl::NDRange(64), detail::cl_buffer(mask),
            detail::cl_offset(mask), detail::cl_stride(mask), parent, width, height);
  cl.launch("ccl_merge", "ccl", variant, "ccl_merge", columns, cl::NDRange(64), parent, width, height);
  cl.launch("ccl_flatten", "ccl", variant, "ccl_flatten", pixels, cl::NDRange(256), parent, width * height);
  cl.launch("ccl_write", "ccl", variant, "ccl_write", image, cl::NDRange(64, 1), parent, detail::cl_buffer(labels),
            detail::cl_offset(labels), detail::cl_stride(labels), width, height);
  if (compact) {
    plan_->numbering->count_on_opencl(executor, labels);
    plan_->numbering->assign_on_opencl(executor, labels, Image(), 0);
    cl.launch("number_compact", "label_numbering", "", "number_compact", image, cl::NDRange(64, 1),
              detail::cl_buffer(labels), detail::cl_offset(labels), detail::cl_stride(labels),
              detail::cl_buffer(plan_->numbering->id_of_label()), width, height);
  }
#endif
}

}  // namespace parvis
