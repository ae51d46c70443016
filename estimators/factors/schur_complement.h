/// The Schur complement of normal equations (normal_equations.h) and the scaled pseudo-inverse it
/// uses (docs/design.md section 5.2).
///
/// Schur complement (eq. schur): for variables split into marginalized m and kept k,
///   H* = H_kk - H_km H_mm^+ H_mk,   b* = b_k - H_km H_mm^+ b_m
/// where ^+ is the pseudo-inverse of the Jacobi-scaled matrix (D H D with D = diag(H)^-1/2,
/// eigenvalues below 1e-10 of the largest dropped), so directions that no factor constrains
/// (the depth of a landmark seen once) neither blow up nor leak into H*.
#pragma once

#include <Eigen/Core>

#include "estimators/factors/normal_equations.h"

namespace viomc::estimators::factors {

/// Eigenvalues of a Jacobi-scaled matrix below this fraction of the largest count as zero: in
/// the scaled pseudo-inverse and in the prior's square root (prior_factor.h).
constexpr double kRelativeEigenvalueFloor = 1e-10;

/// Jacobi scaling D = diag(H)^-1/2 (1 where the diagonal is not positive).
Eigen::VectorXd JacobiScaling(const Eigen::MatrixXd& H);

/// Pseudo-inverse of a symmetric positive semi-definite matrix after Jacobi scaling (see above).
Eigen::MatrixXd ScaledPseudoInverse(const Eigen::MatrixXd& H);
/// The same for a 3x3 block (a landmark's), without heap allocation.
Eigen::Matrix3d ScaledPseudoInverse3(const Eigen::Matrix3d& H);

/// Marginalizes the first `count` variables of `eq` (eq. schur).
NormalEquations SchurComplement(const NormalEquations& eq, int count);

}  // namespace viomc::estimators::factors
