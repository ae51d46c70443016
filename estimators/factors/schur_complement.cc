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
