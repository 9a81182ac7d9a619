// No allocation per frame once a pipeline is warm, and no growth over long runs (CPU backend).
//
// This file replaces the global operator new / delete of the whole test binary with versions that
// forward to malloc / free and, only while `counting` is set, count calls. Every other test sees
// ordinary allocation. Under a sanitizer the replacement is left out (the sanitizers' own new /
// delete find mismatches that a forwarding replacement would hide) and these tests are skipped.
//
// What is counted: operator new on every thread (the caller, the executor's submission thread and
// oneTBB's workers). What is not: malloc-family calls (the CPU backend's image memory, oneTBB's
// internal task pool, the OpenCL runtime), which is why the long-run test also watches the heap.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <malloc.h>
#include <new>
#include <vector>

#include "parvis/ball_tracker.hpp"
#include "parvis/gaussian.hpp"
#include "parvis/obstacle_tracker.hpp"
#include "parvis/threshold.hpp"
#include "parvis/height_histogram.hpp"
#include "parvis/lut_segment.hpp"
#include "parvis/morphology.hpp"
#include "parvis/object_points.hpp"
#include "parvis/opencv.hpp"
#include "parvis/perception.hpp"
#include "parvis/sim/renderer.hpp"
#include "eval/scene_lut.hpp"
#include "parvis/pose.hpp"
#include "parvis/select_classes.hpp"
#include "test_images.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PARVIS_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define PARVIS_TEST_SANITIZED 1
#endif
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

#ifndef PARVIS_TEST_SANITIZED
namespace {
void* counted_malloc(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* counted_aligned(std::size_t size, std::align_val_t alignment) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = nullptr;
  const std::size_t a =
      static_cast<std::size_t>(alignment) < sizeof(void*) ? sizeof(void*) : static_cast<std::size_t>(alignment);
  return posix_memalign(&p, a, size == 0 ? 1 : size) == 0 ? p : nullptr;
}
void* or_throw(void* p) {
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return or_throw(counted_malloc(size)); }
void* operator new[](std::size_t size) { return or_throw(counted_malloc(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new(std::size_t size, std::align_val_t a) { return or_throw(counted_aligned(size, a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return or_throw(counted_aligned(size, a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_aligned(size, a);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
#endif

namespace {

using parvis::Image;
using parvis::PixelFormat;

// operator new calls per call of `frame`, averaged over `frames` calls after `warm` unmeasured ones;
// each call ends with finish(), so the work's own allocations are inside the measured region.
template <typename Frame>
double allocations_per_frame(const parvis::Executor& ex, Frame&& frame, int frames = 200, int warm = 5) {
  for (int i = 0; i < warm; ++i) frame();
  ex.finish();
  allocations.store(0);
  counting.store(true);
  for (int i = 0; i < frames; ++i) {
    frame();
    ex.finish();
  }
  counting.store(false);
  return static_cast<double>(allocations.load()) / frames;
}

class Memory : public testing::Test {
 protected:
  void SetUp() override {
#ifdef PARVIS_TEST_SANITIZED
    GTEST_SKIP() << "operator new is not replaced under a sanitizer (see the top of test_memory.cpp)";
#endif
    // The backend's price of one submission, measured on the cheapest one (a fill): the CPU
    // backend keeps each closure inside a preallocated ring slot, so it must be 0.
    const Image scratch = ex_.allocate(8, 8, PixelFormat::u8);
    per_submission_ = allocations_per_frame(
        ex_, [&] { ex_.fill(scratch, 0); }, 1000);
    EXPECT_EQ(per_submission_, 0.0) << "a CPU submission allocates";
  }

  // A warm frame of kernel code allocates nothing, submissions included.
  void expect_no_allocation(double measured, const char* what) {
    RecordProperty(std::string(what) + "_allocations_per_frame", std::to_string(measured));
    std::printf("[ memory   ] %s: %.2f operator new per frame\n", what, measured);
    EXPECT_EQ(measured, 0.0) << what;
  }

  // A one-class table (an orange ball) on the executor.
  parvis::DeviceLut orange_table() const {
    parvis::Lut lut(parvis::ChannelOrder::bgr, {6, 6, 6});
    lut.add_hsv_class("orange", {{5, 25, 100, 255, 100, 255}});
    return parvis::DeviceLut(ex_, lut);
  }

  const parvis::Executor ex_ = parvis::Executor::cpu(2);
  double per_submission_ = 0;
};

TEST_F(Memory, LutSegmentWithADeviceLut) {
  const parvis::DeviceLut table = orange_table();
  const Image colour = ex_.allocate(512, 424, PixelFormat::bgrx8);
  const Image mask = ex_.allocate(512, 424, PixelFormat::u8);
  ex_.fill(colour, 77);
  expect_no_allocation(allocations_per_frame(ex_, [&] { parvis::lut_segment_class(ex_, colour, table, mask, 0); }),
                       "lut_segment");
}

TEST_F(Memory, SelectClasses) {
  const Image classes = ex_.allocate(512, 424, PixelFormat::u8);
  const Image mask = ex_.allocate(512, 424, PixelFormat::u8);
  expect_no_allocation(allocations_per_frame(ex_, [&] { parvis::select_classes(ex_, classes, mask, 3); }),
                       "select_classes");
}

TEST_F(Memory, MorphologyPlan) {
  const Image in = ex_.allocate(512, 424, PixelFormat::u8);
  const Image out = ex_.allocate(512, 424, PixelFormat::u8);
  parvis::MorphologyPlan plan(ex_, 512, 424);  // erode then dilate: two passes
  expect_no_allocation(allocations_per_frame(ex_, [&] { plan.run(in, out); }), "MorphologyPlan");
}

TEST_F(Memory, HeightHistogramPlan) {
  parvis::HeightHistogramPlan plan(ex_);
  const auto& g = plan.grid();
  std::vector<Image> bands;
  for (int k = 0; k < g.bands(); ++k) bands.push_back(ex_.allocate(g.cols, g.rows, PixelFormat::u32));
  const Image cloud = ex_.allocate(512, 424, PixelFormat::xyz_f32);
  ex_.fill(cloud, 0x44);
  const auto pose = parvis::robot_from_camera(0, 0, 500, 0, 0.3f, 0);
  expect_no_allocation(allocations_per_frame(ex_, [&] { plan.run(cloud, pose, bands); }), "HeightHistogramPlan");
}

TEST_F(Memory, ObjectPoints) {
  const parvis::GroundGrid grid;
  std::vector<Image> bands;
  for (int k = 0; k < 3; ++k) bands.push_back(ex_.allocate(grid.cols, grid.rows, PixelFormat::u32));
  const Image classes = ex_.allocate(grid.cols, grid.rows, PixelFormat::u8);
  const Image objects = ex_.allocate(grid.cols, grid.rows, PixelFormat::u8);
  const parvis::ObjectPointOptions options;
  expect_no_allocation(
      allocations_per_frame(ex_, [&] { parvis::object_points(ex_, bands, classes, objects, grid, 0, 0, options); }),
      "object_points");
}

TEST_F(Memory, GaussianPlanAndThreshold) {
  const Image in = ex_.allocate(160, 160, PixelFormat::u8);
  const Image smooth = ex_.allocate(160, 160, PixelFormat::f32);
  const Image binary = ex_.allocate(160, 160, PixelFormat::u8);
  parvis::GaussianPlan plan(ex_, 160, 160, parvis::obstacle_sigma_x, parvis::obstacle_sigma_y);
  expect_no_allocation(allocations_per_frame(ex_, [&] { plan.run(in, smooth); }), "GaussianPlan");
  expect_no_allocation(allocations_per_frame(ex_, [&] { parvis::threshold(ex_, smooth, binary, 0.12f); }), "threshold");
}

// A warm frame of both kernel chains allocates nothing at all.
TEST_F(Memory, WarmChainsAllocateNothing) {
  const Image colour = ex_.allocate(64, 48, PixelFormat::bgr8);
  const Image mask = ex_.allocate(64, 48, PixelFormat::u8);
  const Image ball = ex_.allocate(64, 48, PixelFormat::u8);
  parvis::Lut lut(parvis::ChannelOrder::bgr, {5, 5, 5});
  lut.add_class("a");
  const parvis::DeviceLut table(ex_, lut);
  parvis::MorphologyPlan morphology(ex_, 64, 48);
  parvis::HeightHistogramPlan histogram(ex_);
  const parvis::GroundGrid& g = histogram.grid();
  std::vector<Image> bands;
  for (int k = 0; k < g.bands(); ++k) bands.push_back(ex_.allocate(g.cols, g.rows, PixelFormat::u32));
  const Image cloud = ex_.allocate(64, 48, PixelFormat::xyz_f32);
  const Image cells = ex_.allocate(g.cols, g.rows, PixelFormat::u8);
  const Image objects = ex_.allocate(g.cols, g.rows, PixelFormat::u8);
  const Image smooth = ex_.allocate(g.cols, g.rows, PixelFormat::f32);
  const Image obstacles = ex_.allocate(g.cols, g.rows, PixelFormat::u8);
  parvis::GaussianPlan gaussian(ex_, g.cols, g.rows, parvis::obstacle_sigma_x, parvis::obstacle_sigma_y);
  const auto pose = parvis::robot_from_camera(0, 0, 500, 0, 0.3f, 0);
  const parvis::ObjectPointOptions options;
  EXPECT_EQ(allocations_per_frame(ex_,
                                  [&] {
                                    parvis::lut_segment(ex_, colour, table, mask);
                                    parvis::select_classes(ex_, mask, ball, 1);
                                    morphology.run(mask, ball);
                                    histogram.run(cloud, pose, bands);
                                    parvis::object_points(ex_, bands, cells, objects, g, 0, 0, options);
                                    gaussian.run(objects, smooth);
                                    parvis::threshold(ex_, smooth, obstacles, 0.12f);
                                  }),
            0.0);
}

TEST_F(Memory, NoHeapGrowthOverALongRun) {
  const parvis::DeviceLut table = orange_table();
  const Image colour = ex_.allocate(320, 240, PixelFormat::bgr8);
  const Image classes = ex_.allocate(320, 240, PixelFormat::u8);
  const Image mask = ex_.allocate(320, 240, PixelFormat::u8);
  const Image ball = ex_.allocate(320, 240, PixelFormat::u8);
  const Image cloud = ex_.allocate(256, 212, PixelFormat::xyz_f32);
  ex_.fill(colour, 90);
  ex_.fill(cloud, 0x45);
  parvis::MorphologyPlan morphology(ex_, 320, 240);
  parvis::HeightHistogramPlan histogram(ex_);
  parvis::GaussianPlan gaussian(ex_, histogram.grid().cols, histogram.grid().rows, parvis::obstacle_sigma_x,
                                parvis::obstacle_sigma_y);
  const parvis::GroundGrid& g = histogram.grid();
  std::vector<Image> bands;
  for (int k = 0; k < g.bands(); ++k) bands.push_back(ex_.allocate(g.cols, g.rows, PixelFormat::u32));
  const Image cells = ex_.allocate(g.cols, g.rows, PixelFormat::u8);
  const Image objects = ex_.allocate(g.cols, g.rows, PixelFormat::u8);
  const Image smooth = ex_.allocate(g.cols, g.rows, PixelFormat::f32);
  const Image obstacles = ex_.allocate(g.cols, g.rows, PixelFormat::u8);
  const auto pose = parvis::robot_from_camera(0, 0, 500, 0, 0.3f, 0);
  auto frame = [&] {
    parvis::lut_segment(ex_, colour, table, classes);
    parvis::select_classes(ex_, classes, mask, 1);
    morphology.run(mask, ball);
    histogram.run(cloud, pose, bands);
    parvis::object_points(ex_, bands, cells, objects, g, 0, 0, {});
    gaussian.run(objects, smooth);
    parvis::threshold(ex_, smooth, obstacles, 0.12f);
    ex_.finish();
  };
  for (int i = 0; i < 200; ++i) frame();
  const std::size_t before = mallinfo2().uordblks;
  for (int i = 0; i < 3000; ++i) frame();
  const std::size_t after = mallinfo2().uordblks;
  std::printf("[ memory   ] heap in use: %zu bytes before, %zu after 3000 more frames\n", before, after);
  EXPECT_LE(after, before + 64 * 1024) << "the heap grew by " << (after - before) << " bytes over 3000 frames";
}

}  // namespace

namespace {

// The whole detection pipeline (registration with the fused LUT, both detectors, the filters and
// the per-stage timings) on a warm CPU executor: a frame allocates nothing.
TEST(MemoryPipeline, WarmPerceptionFrameAllocatesNothing) {
#ifdef PARVIS_TEST_SANITIZED
  GTEST_SKIP() << "operator new is not replaced under a sanitizer (see the top of test_memory.cpp)";
#endif
  const parvis::Executor ex = parvis::Executor::cpu(2);
  const parvis::sim::Renderer renderer;
  const parvis::sim::Frame frame = renderer.render(parvis::sim::default_scene(), 0);
  parvis::Perception perception(ex, parvis::sim::camera_model(renderer.rig()), parvis_examples::scene_lut(),
                                frame.robot_from_depth);
  perception.set_field_pose(frame.field_from_robot);
  const Image depth = ex.upload(parvis::host_view(frame.depth));
  const Image colour = ex.upload(parvis::host_view(frame.colour));
  std::size_t balls = 0;
  const double per_frame = allocations_per_frame(
      ex, [&] { balls = perception.process(depth, colour).balls.size(); }, 50);
  std::printf("[ memory   ] Perception::process: %.2f operator new per frame\n", per_frame);
  EXPECT_EQ(per_frame, 0.0);
  EXPECT_EQ(balls, 2u);  // it really ran the pipeline
  // From host buffers too: the CPU backend wraps the caller's buffers once and reuses the wrap.
  const double per_host_frame = allocations_per_frame(
      ex,
      [&] { balls = perception.process(parvis::host_view(frame.depth), parvis::host_view(frame.colour)).balls.size(); },
      50);
  std::printf("[ memory   ] Perception::process from host buffers: %.2f operator new per frame\n", per_host_frame);
  EXPECT_EQ(per_host_frame, 0.0);
  EXPECT_EQ(balls, 2u);
}

}  // namespace

namespace {

// operator new calls per call of `frame` on the host alone (the trackers have no executor).
template <typename Frame>
double host_allocations_per_frame(Frame&& frame, int frames, int warm = 50) {
  for (int i = 0; i < warm; ++i) frame();
  allocations.store(0);
  counting.store(true);
  for (int i = 0; i < frames; ++i) frame();
  counting.store(false);
  return static_cast<double>(allocations.load()) / frames;
}

// Warm trackers allocate nothing: tracks start, are confirmed, coast and are dropped in fixed slots,
// with clutter and with more detections than tracks.
TEST(MemoryTracking, WarmTrackersAllocateNothing) {
#ifdef PARVIS_TEST_SANITIZED
  GTEST_SKIP() << "operator new is not replaced under a sanitizer (see the top of test_memory.cpp)";
#endif
  parvis::BallTracker balls;
  parvis::ObstacleTracker obstacles;
  std::vector<parvis::BallMeasurement> ball_detections(5);
  std::vector<parvis::ObstacleMeasurement> obstacle_detections(12);
  int frame = 0;
  double sink = 0;
  const auto step = [&] {
    const double t = frame / 30.0;
    // A rolling ball seen 4 frames in 5, and clutter that changes every frame.
    ball_detections[0].position_mm = {2000 + 500 * t, 300, 110};
    for (std::size_t i = 1; i < ball_detections.size(); ++i)
      ball_detections[i].position_mm = {1000.0 * i + 37 * (frame % 11), -800.0 * i + 53 * (frame % 7), 110};
    for (std::size_t i = 0; i < obstacle_detections.size(); ++i)
      obstacle_detections[i].position_mm = {700.0 * i + (i % 3 == 0 ? 61.0 * (frame % 13) : 200 * t), 400.0 * i};
    const std::size_t ball_count = frame % 5 == 4 ? 0 : 1 + static_cast<std::size_t>(frame % 5);
    balls.update(t, {100.0 * t, 0, 0.1 * t}, ball_detections.data(), ball_count);
    obstacles.update(t, {100.0 * t, 0, 0.1 * t}, obstacle_detections.data(), 6 + static_cast<std::size_t>(frame % 7));
    if (balls.ball() != nullptr) {
      const parvis::BallState ahead = balls.predict(t + 0.5);
      const auto landing = balls.landing();
      const auto crossing = balls.line_crossing({9000, -1000}, {9000, 1000});
      sink += ahead.position_mm.x() + (landing ? landing->time_s : 0) + (crossing ? crossing->time_s : 0);
    }
    ++frame;
  };
  const double per_frame = host_allocations_per_frame(step, 3000);
  std::printf("[ memory   ] BallTracker + ObstacleTracker update: %.2f operator new per frame\n", per_frame);
  EXPECT_EQ(per_frame, 0.0);
  ASSERT_NE(balls.ball(), nullptr);  // it really tracked
  EXPECT_GE(obstacles.track_count(), 6u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
