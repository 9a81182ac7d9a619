#pragma once
// Checks the trackers share: every value they take must be finite, every covariance a covariance.

#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "parvis/error.hpp"

namespace parvis::detail {

template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

// Symmetric (to a relative 1e-9) and positive definite: what a Kalman filter may take as a noise.
template <int N>
bool is_covariance(const Eigen::Matrix<double, N, N>& m) {
  if (!m.allFinite()) return false;
  const double scale = m.cwiseAbs().maxCoeff();
  if (!((m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) return false;
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(m);
  return llt.info() == Eigen::Success;
}

// Every scalar a tracker takes is bounded as well as finite: squares and fourth powers of it
// (covariances over a time step) must stay finite in double. 1e9 is beyond any physical value in
// millimetres and seconds that a robot meets (1000 km, 31 years).
constexpr double max_tracking_value = 1e9;

inline void require_finite_scalar(double value, const char* function, const char* prefix, const char* field,
                                  bool positive) {
  require_field(std::isfinite(value) && (positive ? value > 0 : value >= 0) && value <= max_tracking_value, function,
                prefix, field, [&] {
                  return std::string(positive ? "must be > 0" : "must be >= 0") + " and at most 1e9, got " +
                         std::to_string(value);
                });
}

// A time or a pose coordinate: finite and within +-1e9.
inline bool within_tracking_range(double value) { return std::abs(value) <= max_tracking_value; }

// "<function>: <array>[<index>].<problem>" unless the condition holds.
// The checks every tracker's update makes of its clock and pose.
inline void require_time_and_pose(double time_s, bool started, double last_time_s, double x_mm, double y_mm,
                                  double heading, const char* function) {
  require(within_tracking_range(time_s), function, "time_s", "must be finite and within +-1e9 s");
  require(!started || time_s > last_time_s, function, "time_s", [&] {
    return "must be later than the last update's " + std::to_string(last_time_s) + ", got " + std::to_string(time_s);
  });
  require(within_tracking_range(x_mm) && within_tracking_range(y_mm) && within_tracking_range(heading), function,
          "robot", "pose must be finite and within +-1e9 (mm, rad)");
}

// A measurement's position: within 1 km of the robot (no camera sees farther; and so that the
// squares in the filter stay finite).
template <typename Vector>
bool plausible_position(const Vector& position_mm) {
  return position_mm.allFinite() && position_mm.cwiseAbs().maxCoeff() <= 1e6;
}

// A measurement covariance: a covariance, with variances at most (1 km)^2.
template <int N>
bool plausible_covariance(const Eigen::Matrix<double, N, N>& m) {
  return is_covariance<N>(m) && m.diagonal().maxCoeff() <= 1e12;
}

inline void require_element(bool condition, const char* function, const char* array, std::size_t index,
                            const char* problem) {
  if (!condition) throw_error(std::string(function) + ": " + array + "[" + std::to_string(index) + "]." + problem);
}

// The checks of a tracker's measurement array: at most `max` of them, not null when there are
// any, each within range with a plausible covariance of its dimension N.
template <int N, typename Measurement>
void require_measurements(const Measurement* measurements, std::size_t count, int max, const char* function) {
  require(count <= static_cast<std::size_t>(max), function, "measurements", [&] {
    return "are " + std::to_string(count) + ", more than config.max_measurements " + std::to_string(max);
  });
  require(count == 0 || measurements != nullptr, function, "measurements", "is null with a count above 0");
  for (std::size_t i = 0; i < count; ++i) {
    require_element(plausible_position(measurements[i].position_mm), function, "measurements", i,
                    "position_mm is not finite or more than 1 km from the robot");
    require_element(plausible_covariance<N>(measurements[i].covariance), function, "measurements", i,
                    "covariance is not symmetric positive definite with variances up to 1e12");
  }
}

}  // namespace parvis::detail
