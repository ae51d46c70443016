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
#include <vector>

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

/// A rank-revealing square root A ~ R^T R of a symmetric positive semi-definite A (n x n) whose
/// columns form consecutive blocks (a variable each): BlockPivotedCholesky.
struct BlockSquareRoot {
  Eigen::MatrixXd R;            ///< rank x n: one row per pivot, in pivot order
  std::vector<int> pivots;      ///< the column of each row's pivot (R(k, pivots[k]) > 0)
  std::vector<int> blocks;      ///< runs of rows whose pivots are in one block: that block
  std::vector<int> block_rows;  ///< and the number of rows in the run
};

/// Pivoted Cholesky with the pivots taken block by block where that is safe: at each step the
/// largest remaining diagonal d_max of the Schur complement S is found; if d_max <= `floor` the
/// factor stops (S_left = the rest, PSD, trace <= (n - rank) * floor: A = R^T R + S_left).
/// Otherwise the pivot is the column of the earliest block whose diagonal is at least
/// `threshold` * d_max (the largest of that block's), row = S(c, :) / sqrt(S_cc), S -= row^T row.
/// threshold = 1 is the classic rank-revealing choice (the largest diagonal each step);
/// a smaller one follows the block order more closely, so the rows of the first pivots' block
/// read every column while the last ones read few (R is upper triangular in pivot order), at a
/// growth of round-off bounded by 1 / threshold per step. Taking the blocks strictly in order
/// instead would pivot on round-off (a near-zero diagonal while large ones remain) and lose
/// the positive semi-definiteness of S. Cost n^3 / 3.
BlockSquareRoot BlockPivotedCholesky(const Eigen::MatrixXd& A, const std::vector<int>& block_sizes,
                                     double floor, double threshold);

/// Marginalizes the first `count` variables of `eq` (eq. schur).
NormalEquations SchurComplement(const NormalEquations& eq, int count);

}  // namespace viomc::estimators::factors
