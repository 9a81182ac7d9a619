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

inline void require_finite_scalar(double value, const char* function, const char* prefix, const char* field,
                                  bool positive) {
  require_field(std::isfinite(value) && (positive ? value > 0 : value >= 0), function, prefix, field, [&] {
    return std::string(positive ? "must be finite and > 0, got " : "must be finite and >= 0, got ") +
           std::to_string(value);
  });
}

// "<function>: <array>[<index>].<problem>" unless the condition holds.
inline void require_element(bool condition, const char* function, const char* array, std::size_t index,
                            const char* problem) {
  if (!condition) throw_error(std::string(function) + ": " + array + "[" + std::to_string(index) + "]." + problem);
}

}  // namespace parvis::detail
