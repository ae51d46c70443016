/// The linear prior that marginalized factors leave behind (docs/design.md section 5.2).
///
/// Linear prior (eq. prior): the marginalized factors, to second order about the linearization
/// point x0 (fixed from then on), are 0.5 |r0 + J (x [-] x0)|^2 + const with
///   J = S^1/2 U^T D^-1,  r0 = S^-1/2 U^T D b*,   D H* D = U S U^T (S > 0 part)
/// so J^T J = H* and J^T r0 = b* (H*, b*: the Schur complement of schur_complement.h, D its
/// Jacobi scaling). Here x [-] x0 is the pose manifold's Minus (Log(R0^T R), T - T0) for poses
/// and x - x0 otherwise; its Jacobian for a pose is
///   d (x [-] x0) / d delta = blockdiag(Jr^-1(Log(R0^T R)), I)   (right perturbation of x).
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "estimators/factors/normal_equations.h"

namespace viomc::estimators::factors {

/// The linear prior r = r0 + J (x [-] x0) over some variables (eq. prior).
class PriorFactor final : public ceres::CostFunction {
 public:
  /// variables: the blocks it constrains (their current values become x0); J has one column per
  /// tangent dimension, in order.
  PriorFactor(const std::vector<Variable>& variables, const Eigen::MatrixXd& J,
              const Eigen::VectorXd& r0);
  /// The prior of marginalized normal equations at their linearization point (eq. prior).
  static std::unique_ptr<PriorFactor> FromNormalEquations(const NormalEquations& eq);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  /// The constrained parameter blocks, in the order Evaluate takes them.
  std::vector<double*> Blocks() const;
  const std::vector<Variable>& variables() const { return variables_; }
  const Eigen::MatrixXd& J() const { return J_; }
  const Eigen::VectorXd& r0() const { return r0_; }
  /// The linearization point x0: one ambient vector per variable, in order.
  const std::vector<std::vector<double>>& x0() const { return x0_; }

 private:
  std::vector<Variable> variables_;
  std::vector<std::vector<double>> x0_;
  std::vector<int> offsets_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd r0_;
};

}  // namespace viomc::estimators::factors
