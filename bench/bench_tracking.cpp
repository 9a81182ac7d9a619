// tracking/<tracker>/<tracks>: one update of a warm tracker per iteration, every track measured,
// at 30 Hz of simulated time on one core. Beside it: OpenCV's cv::KalmanFilter doing one
// predict + correct of the same state size per track (the closest OpenCV equivalent: one model, no
// gate, no assignment), the seed-003 reference filter, and a memcpy of the bytes each update reads
// and writes per track (two models' state and covariance, and the published track). The trackers
// are host code without an executor, so there is no OpenCL variant.
#include <cmath>
#include <random>
#include <vector>

#ifdef PARVIS_BENCH_OPENCV_VIDEO
#include <opencv2/video/tracking.hpp>
#endif

#include "parvis/ball_tracker.hpp"
#include "parvis/obstacle_tracker.hpp"
#include "parvis/reference_ball_filter.hpp"
#include "support/bench_support.hpp"

namespace {

constexpr double frame_s = 1.0 / 30;
constexpr std::size_t ball_track_bytes = sizeof(parvis::BallTracker::Track);
constexpr std::size_t obstacle_track_bytes = sizeof(parvis::ObstacleTracker::Track);

// Balls (or obstacles) 1.5 m apart moving on circles, so that tracks live for ever; with noise.
Eigen::Vector2d moving_point(int i, double t) {
  return {2000 + 1500.0 * i + 400 * std::cos(t + i), -3000 + 1500.0 * i + 400 * std::sin(t + i)};
}

void ball_tracker(benchmark::State& state, int tracks) {
  parvis::BallTracker tracker;
  std::vector<parvis::BallMeasurement> ms(static_cast<std::size_t>(tracks));
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 10);
  double t = 0;
  for (auto _ : state) {
    t += frame_s;
    for (int i = 0; i < tracks; ++i) {
      const Eigen::Vector2d p = moving_point(i, t);
      ms[static_cast<std::size_t>(i)].position_mm = {p.x() + noise(rng), p.y() + noise(rng), 110 + noise(rng)};
    }
    tracker.update(t, {}, ms);
    benchmark::DoNotOptimize(tracker.track(0).position_mm.data());
  }
  state.SetItemsProcessed(state.iterations() * tracks);  // items = track updates
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * tracks * ball_track_bytes));
}

void obstacle_tracker(benchmark::State& state, int tracks) {
  parvis::ObstacleTracker tracker;
  std::vector<parvis::ObstacleMeasurement> ms(static_cast<std::size_t>(tracks));
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, 40);
  double t = 0;
  for (auto _ : state) {
    t += frame_s;
    for (int i = 0; i < tracks; ++i)
      ms[static_cast<std::size_t>(i)].position_mm = moving_point(i, t) + Eigen::Vector2d(noise(rng), noise(rng));
    tracker.update(t, {}, ms);
    benchmark::DoNotOptimize(tracker.track(0).position_mm.data());
  }
  state.SetItemsProcessed(state.iterations() * tracks);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * tracks * obstacle_track_bytes));
}

void reference_filter(benchmark::State& state) {
  parvis::ReferenceBallFilter filter;
  parvis::BallMeasurement m;
  double t = 0;
  for (auto _ : state) {
    t += frame_s;
    const Eigen::Vector2d p = moving_point(0, t);
    m.position_mm = {p.x(), p.y(), 110};
    filter.update(t, {}, &m);
    benchmark::DoNotOptimize(filter.position_mm().data());
  }
  state.SetItemsProcessed(state.iterations());
}

#ifdef PARVIS_BENCH_OPENCV_VIDEO
// cv::KalmanFilter with a 6-state constant-velocity model and 3-D measurements, per track.
void opencv_kalman(benchmark::State& state, int tracks) {
  std::vector<cv::KalmanFilter> filters;
  for (int i = 0; i < tracks; ++i) {
    cv::KalmanFilter kf(6, 3, 0, CV_64F);
    cv::setIdentity(kf.transitionMatrix);
    for (int k = 0; k < 3; ++k) kf.transitionMatrix.at<double>(k, k + 3) = frame_s;
    kf.measurementMatrix = cv::Mat::zeros(3, 6, CV_64F);
    for (int k = 0; k < 3; ++k) kf.measurementMatrix.at<double>(k, k) = 1;
    cv::setIdentity(kf.processNoiseCov, cv::Scalar::all(1.0));
    cv::setIdentity(kf.measurementNoiseCov, cv::Scalar::all(100.0));
    cv::setIdentity(kf.errorCovPost, cv::Scalar::all(1e4));
    filters.push_back(kf);
  }
  cv::Mat z(3, 1, CV_64F);
  double t = 0;
  for (auto _ : state) {
    t += frame_s;
    for (int i = 0; i < tracks; ++i) {
      const Eigen::Vector2d p = moving_point(i, t);
      z.at<double>(0) = p.x();
      z.at<double>(1) = p.y();
      z.at<double>(2) = 110;
      filters[static_cast<std::size_t>(i)].predict();
      benchmark::DoNotOptimize(filters[static_cast<std::size_t>(i)].correct(z).data);
    }
  }
  state.SetItemsProcessed(state.iterations() * tracks);
}
#endif

const bool registered = [] {
  for (int tracks : {1, 4, 8}) {
    const std::string tail = "/" + std::to_string(tracks) + "_tracks";
    parvis_bench::add("tracking/ball_tracker" + tail, [=](benchmark::State& s) { ball_tracker(s, tracks); });
#ifdef PARVIS_BENCH_OPENCV_VIDEO
    parvis_bench::add("tracking/opencv_kalman_6x3" + tail, [=](benchmark::State& s) { opencv_kalman(s, tracks); });
#endif
    parvis_bench::add_memcpy("tracking/memcpy_ball_tracks" + tail, ball_track_bytes * static_cast<std::size_t>(tracks));
  }
  for (int tracks : {1, 10, 30}) {
    const std::string tail = "/" + std::to_string(tracks) + "_tracks";
    parvis_bench::add("tracking/obstacle_tracker" + tail, [=](benchmark::State& s) { obstacle_tracker(s, tracks); });
    parvis_bench::add_memcpy("tracking/memcpy_obstacle_tracks" + tail,
                             obstacle_track_bytes * static_cast<std::size_t>(tracks));
  }
  parvis_bench::add("tracking/reference_filter/1_tracks", reference_filter);
  return true;
}();

}  // namespace
