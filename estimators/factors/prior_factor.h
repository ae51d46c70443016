/// The linear prior that marginalized factors leave behind (docs/design.md section 5.2).
///
/// Linear prior (eq. prior): the marginalized factors, to second order about the linearization
/// point x0 (fixed from then on), are 0.5 |r0 + J (x [-] x0)|^2 + const with
///   J = R D^-1,  R^T r0 = D b*  (on R's pivot columns),   D H* D = R^T R + S_left
/// so J^T J = H* and J^T r0 = b* up to S_left (H*, b*: the Schur complement of
/// schur_complement.h, D its Jacobi scaling; R its BlockPivotedCholesky factor, S_left the
/// part under the floor, PSD with trace <= 1e-10 per column without pivot). R is upper
/// triangular in pivot order, which follows the variables' order where the pivot threshold
/// allows, so its later rows read fewer variables: Pieces splits the rows into ~8 linear priors
/// of consecutive rows, each over the variables its rows read, and Ceres' outer products over
/// them cost ~n^3 / 3 instead of n^3 for one dense block. Here x [-] x0 is the pose manifold's
/// Minus (Log(R0^T R), T - T0) for poses and x - x0 otherwise; its Jacobian for a pose is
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
  /// The same with the linearization point x0 given (one ambient vector per variable).
  PriorFactor(const std::vector<Variable>& variables, const std::vector<std::vector<double>>& x0,
              const Eigen::MatrixXd& J, const Eigen::VectorXd& r0);
  /// The prior of marginalized normal equations at their linearization point (eq. prior).
  static std::unique_ptr<PriorFactor> FromNormalEquations(const NormalEquations& eq);

  /// The prior as a sum of linear priors with the same x0: one per run of consecutive rows of
  /// the triangular factor (FromNormalEquations: whole variables' runs, each at least 1/8 of
  /// the rows), over the variables those rows read; the whole prior as one piece otherwise.
  /// Their squared residuals sum to this one's.
  std::vector<std::unique_ptr<PriorFactor>> Pieces() const;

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
  std::vector<int> piece_rows_;  ///< rows per piece (FromNormalEquations), else empty
};

}  // namespace viomc::estimators::factors
