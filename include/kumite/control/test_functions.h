#pragma once
// The classic test functions CMA-ES is measured on (Hansen's tutorial and papers), shared by
// the CMA-ES tests and kumite-bench cmaes so both measure the same problems.

#include <Eigen/Core>
#include <cmath>

namespace kumite::test_functions {

/// f = Σ x_i².
inline double sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

/// Condition 1e6: f = Σ 10^(6(i−1)/(n−1)) x_i² (the plain sphere in one dimension).
inline double ellipsoid(const Eigen::VectorXd& x) {
  const auto n = x.size();
  double f = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    f += std::pow(10.0, n > 1 ? 6.0 * static_cast<double>(i) / static_cast<double>(n - 1) : 0.0) * x[i] * x[i];
  return f;
}

/// f = Σ 100 (x_i² − x_{i+1})² + (x_i − 1)², minimum 0 at (1, ..., 1).
inline double rosenbrock(const Eigen::VectorXd& x) {
  double f = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i] * x[i] - x[i + 1], b = x[i] - 1;
    f += 100 * a * a + b * b;
  }
  return f;
}

}  // namespace kumite::test_functions
