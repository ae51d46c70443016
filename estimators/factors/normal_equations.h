/// Linearization of factors into normal equations (docs/design.md section 5.2).
///
/// Normal equations (eq. normal_equations): at the current values, every factor f with whitened
/// residual r_f and tangent Jacobian J_f (J_ambient * PlusJacobian) adds
///   H += w_f J_f^T J_f,   b += w_f J_f^T r_f,   w_f = rho'(|r_f|^2)
/// (the robust loss as an iteratively reweighted least-squares weight, without Triggs' second-
/// order correction, so H stays positive semi-definite). The step of Gauss-Newton is H dx = -b.
/// Variables may be eliminated while the equations are built, each by the Schur complement of
/// schur_complement.h (eq. schur); landmarks, each coupled only to poses, are eliminated one 3x3
/// block at a time.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <vector>

namespace viomc::estimators::factors {

/// A residual block: its cost, its loss and the parameter blocks it reads.
struct FactorRef {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;  ///< nullptr: plain least squares
  std::vector<double*> blocks;                ///< parameter blocks, in the cost's order
};

/// A variable of the normal equations: a parameter block, a pose (PoseManifold) or Euclidean.
struct Variable {
  double* values = nullptr;
  int size = 0;          ///< ambient size: 7 for a pose
  bool is_pose = false;  ///< true: tangent 6 through the pose manifold
  int TangentSize() const { return is_pose ? 6 : size; }
};

/// Normal equations H dx = -b over the tangent spaces of `variables` (in that order).
struct NormalEquations {
  std::vector<Variable> variables;
  std::vector<int> offsets;  ///< tangent offset of each variable
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
  int Dim() const { return static_cast<int>(b.size()); }
};

/// Linearizes `factors` at the current values (eq. normal_equations) over `dense`, eliminating
/// the `eliminated` variables by Schur complement (eq. schur); a factor may touch at most one
/// eliminated variable. Parameter blocks in neither list are held fixed. Returns false when a
/// factor cannot be evaluated.
bool BuildNormalEquations(const std::vector<FactorRef>& factors, const std::vector<Variable>& dense,
                          const std::vector<Variable>& eliminated, NormalEquations* out);

}  // namespace viomc::estimators::factors
