/// The one numeric-Jacobian helper of the test suite: central differences, and a comparison that
/// prints both matrices when they differ.
///
/// Tolerance guidance: with step h the central difference has truncation error h^2/6 |f'''| and
/// rounding error ~ eps |f| / h; h = 1e-6 balances them near 1e-10 for O(1) functions, so an
/// analytic Jacobian that is right agrees to ~1e-8, and a wrong term shows up at O(1).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <functional>
#include <sstream>

namespace viomc::testing {

/// d f / d x at x by central differences along each coordinate of x (a tangent-space increment
/// when f applies x as a perturbation, e.g. f(d) = Log(R0^T R Exp(d))).
inline Eigen::MatrixXd NumericJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

/// Passes when |analytic - numeric|_max <= tol * max(1, |numeric|_max); prints both otherwise.
inline ::testing::AssertionResult MatricesNear(const Eigen::MatrixXd& analytic,
                                               const Eigen::MatrixXd& numeric, double tol) {
  if (analytic.rows() != numeric.rows() || analytic.cols() != numeric.cols()) {
    return ::testing::AssertionFailure() << "size " << analytic.rows() << "x" << analytic.cols()
                                         << " vs " << numeric.rows() << "x" << numeric.cols();
  }
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  const double err = (analytic - numeric).cwiseAbs().maxCoeff();
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  std::ostringstream out;
  const Eigen::IOFormat fmt(10, 0, ", ", "\n", "  [", "]");
  out << "max |difference| " << err << " > " << tol * scale << "\nanalytic:\n"
      << analytic.format(fmt) << "\nnumeric:\n"
      << numeric.format(fmt) << "\ndifference:\n"
      << (analytic - numeric).format(fmt);
  return ::testing::AssertionFailure() << out.str();
}

}  // namespace viomc::testing
