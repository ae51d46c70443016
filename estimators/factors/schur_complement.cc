#include "estimators/factors/schur_complement.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace viomc::estimators::factors {

namespace {

/// D = diag(H)^-1/2 (1 where the diagonal is not positive) for N x N (N may be Eigen::Dynamic).
template <int N>
Eigen::Matrix<double, N, 1> JacobiScalingOf(const Eigen::Matrix<double, N, N>& H) {
  Eigen::Matrix<double, N, 1> d(H.rows());
  for (Eigen::Index i = 0; i < H.rows(); ++i) d(i) = H(i, i) > 0 ? 1.0 / std::sqrt(H(i, i)) : 1.0;
  return d;
}

/// The scaled pseudo-inverse of the file comment for N x N (fixed size: no heap).
template <int N>
Eigen::Matrix<double, N, N> ScaledPseudoInverseOf(const Eigen::Matrix<double, N, N>& H) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  const Vec d = JacobiScalingOf<N>(H);
  const Mat Hs = d.asDiagonal() * H * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Mat> eig(0.5 * (Hs + Hs.transpose()));
  const Vec& s = eig.eigenvalues();
  const double floor = kRelativeEigenvalueFloor * std::max(s.maxCoeff(), 0.0);
  Vec s_inv(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i)
    s_inv(i) = s(i) > floor && s(i) > 0 ? 1.0 / s(i) : 0.0;
  return d.asDiagonal() * eig.eigenvectors() * s_inv.asDiagonal() * eig.eigenvectors().transpose() *
         d.asDiagonal();
}

}  // namespace

Eigen::VectorXd JacobiScaling(const Eigen::MatrixXd& H) {
  return JacobiScalingOf<Eigen::Dynamic>(H);
}

Eigen::MatrixXd ScaledPseudoInverse(const Eigen::MatrixXd& H) {
  return ScaledPseudoInverseOf<Eigen::Dynamic>(H);
}

Eigen::Matrix3d ScaledPseudoInverse3(const Eigen::Matrix3d& H) {
  return ScaledPseudoInverseOf<3>(H);
}

BlockSquareRoot BlockPivotedCholesky(const Eigen::MatrixXd& A, const std::vector<int>& block_sizes,
                                     double floor, double threshold) {
  const Eigen::Index n = A.rows();
  std::vector<int> block_of;
  for (size_t b = 0; b < block_sizes.size(); ++b)
    block_of.insert(block_of.end(), block_sizes[b], b);
  // S: the Schur complement still to factor in its lower right corner, the rows of R found so
  // far above it (positions permuted as `column`: position j holds column column[j] of A).
  Eigen::MatrixXd S = 0.5 * (A + A.transpose());
  std::vector<int> column(n);
  for (Eigen::Index j = 0; j < n; ++j) column[j] = static_cast<int>(j);
  BlockSquareRoot out;
  Eigen::Index k = 0;
  for (; k < n; ++k) {
    double largest = 0.0;
    for (Eigen::Index j = k; j < n; ++j) largest = std::max(largest, S(j, j));
    if (!(largest > floor)) break;
    Eigen::Index c = -1;
    for (Eigen::Index j = k; j < n; ++j) {
      if (S(j, j) < threshold * largest) continue;
      if (c < 0 || block_of[column[j]] < block_of[column[c]] ||
          (block_of[column[j]] == block_of[column[c]] && S(j, j) > S(c, c))) {
        c = j;
      }
    }
    S.row(k).swap(S.row(c));
    S.col(k).swap(S.col(c));
    std::swap(column[k], column[c]);
    const Eigen::Index m = n - k - 1;
    S(k, k) = std::sqrt(S(k, k));
    S.row(k).tail(m) /= S(k, k);
    const Eigen::RowVectorXd row = S.row(k).tail(m);
    S.bottomRightCorner(m, m).noalias() -= row.transpose() * row;
    const int block = block_of[column[k]];
    if (out.block_rows.empty() || out.pivots.empty() || block_of[out.pivots.back()] != block) {
      out.blocks.push_back(block);
      out.block_rows.push_back(0);
    }
    ++out.block_rows.back();
    out.pivots.push_back(column[k]);
  }
  out.R = Eigen::MatrixXd::Zero(k, n);
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = i; j < n; ++j) out.R(i, column[j]) = S(i, j);
  }
  return out;
}

NormalEquations SchurComplement(const NormalEquations& eq, int count) {
  NormalEquations out;
  const int m = count < static_cast<int>(eq.variables.size()) ? eq.offsets[count] : eq.Dim();
  const int k = eq.Dim() - m;
  out.variables.assign(eq.variables.begin() + count, eq.variables.end());
  for (size_t i = count; i < eq.variables.size(); ++i) out.offsets.push_back(eq.offsets[i] - m);
  const Eigen::MatrixXd H_mm_inv = ScaledPseudoInverse(eq.H.topLeftCorner(m, m));
  const Eigen::MatrixXd W = eq.H.bottomLeftCorner(k, m) * H_mm_inv;
  out.H = eq.H.bottomRightCorner(k, k) - W * eq.H.topRightCorner(m, k);
  out.H = 0.5 * (out.H + out.H.transpose()).eval();
  out.b = eq.b.tail(k) - W * eq.b.head(m);
  return out;
}

}  // namespace viomc::estimators::factors
