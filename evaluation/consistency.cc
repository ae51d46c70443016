#include "evaluation/consistency.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/so3.h"

namespace viomc::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename T>
void GrowTo(std::vector<T>* v, size_t n, const T& fill) {
  if (v->size() < n) v->resize(n, fill);
}

}  // namespace

Vec9 StateError(const core::NavState& truth, const core::NavState& estimate) {
  Vec9 e;
  e.segment<3>(0) = core::Log(truth.R_sb.transpose() * estimate.R_sb);
  e.segment<3>(3) = estimate.T_sb - truth.T_sb;
  e.segment<3>(6) = estimate.V_sb - truth.V_sb;
  return e;
}

double MahalanobisSquared(const Eigen::VectorXd& e, const Eigen::MatrixXd& P) {
  if (P.rows() != e.size() || P.cols() != e.size() || !P.allFinite() || !e.allFinite()) return kNaN;
  if (!P.isApprox(P.transpose(), 1e-9)) return kNaN;
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return kNaN;
  // e^T P^-1 e = |L^-1 e|^2 with P = L L^T.
  return llt.matrixL().solve(e).squaredNorm();
}

Nees ComputeNees(const core::NavState& truth, const core::NavEstimate& estimate) {
  const Vec9 e = StateError(truth, estimate.x);
  Nees nees;
  nees.pose = MahalanobisSquared(e.head<6>(), estimate.P.topLeftCorner<6, 6>());
  nees.state = MahalanobisSquared(e, estimate.P.topLeftCorner<9, 9>());
  const core::Mat3& R = estimate.x.R_sb;
  const core::Vec3 e_s = R * e.head<3>();
  const core::Mat3 P_s = R * estimate.P.topLeftCorner<3, 3>() * R.transpose();
  nees.roll_pitch = MahalanobisSquared(e_s.head<2>(), P_s.topLeftCorner<2, 2>());
  nees.yaw = MahalanobisSquared(e_s.tail<1>(), P_s.bottomRightCorner<1, 1>());
  nees.position = MahalanobisSquared(e.segment<3>(3), estimate.P.block<3, 3>(3, 3));
  nees.velocity = MahalanobisSquared(e.segment<3>(6), estimate.P.block<3, 3>(6, 6));
  return nees;
}

void ErrorMomentSums::Add(const std::vector<Vec9>& errors) {
  GrowTo(&count, errors.size(), int64_t{0});
  GrowTo(&sum_eeT, errors.size(), Mat9(Mat9::Zero()));
  for (size_t t = 0; t < errors.size(); ++t) {
    ++count[t];
    sum_eeT[t].noalias() += errors[t] * errors[t].transpose();
  }
}

void ErrorMomentSums::Merge(const ErrorMomentSums& other) {
  GrowTo(&count, other.frames(), int64_t{0});
  GrowTo(&sum_eeT, other.frames(), Mat9(Mat9::Zero()));
  for (size_t t = 0; t < other.frames(); ++t) {
    count[t] += other.count[t];
    sum_eeT[t] += other.sum_eeT[t];
  }
}

Mat9 ErrorMomentSums::Covariance(size_t frame) const {
  if (frame >= frames() || count[frame] < 2) return Mat9::Constant(kNaN);
  return sum_eeT[frame] / static_cast<double>(count[frame] - 1);
}

Mat9 ErrorMomentSums::MeanSampleCovariance() const {
  Mat9 sum = Mat9::Zero();
  size_t used = 0;
  for (size_t t = 0; t < frames(); ++t) {
    if (count[t] < 2) continue;
    sum += Covariance(t);
    ++used;
  }
  return used ? Mat9(sum / static_cast<double>(used)) : Mat9(Mat9::Constant(kNaN));
}

std::vector<double> ErrorMomentSums::FrobeniusNorms() const {
  std::vector<double> norms(frames(), kNaN);
  for (size_t t = 0; t < frames(); ++t) {
    if (count[t] >= 2) norms[t] = Covariance(t).norm();
  }
  return norms;
}

void NeesSums::Add(const std::vector<Nees>& nees) {
  GrowTo(&count, nees.size(), int64_t{0});
  GrowTo(&sum_pose, nees.size(), 0.0);
  GrowTo(&sum_state, nees.size(), 0.0);
  for (size_t t = 0; t < nees.size(); ++t) {
    if (!std::isfinite(nees[t].pose) || !std::isfinite(nees[t].state)) continue;
    ++count[t];
    sum_pose[t] += nees[t].pose;
    sum_state[t] += nees[t].state;
  }
}

void NeesSums::Merge(const NeesSums& other) {
  GrowTo(&count, other.count.size(), int64_t{0});
  GrowTo(&sum_pose, other.count.size(), 0.0);
  GrowTo(&sum_state, other.count.size(), 0.0);
  for (size_t t = 0; t < other.count.size(); ++t) {
    count[t] += other.count[t];
    sum_pose[t] += other.sum_pose[t];
    sum_state[t] += other.sum_state[t];
  }
}

Nees NeesSums::Average(size_t frame) const {
  if (frame >= count.size() || count[frame] == 0) return {kNaN, kNaN};
  const double n = static_cast<double>(count[frame]);
  return {sum_pose[frame] / n, sum_state[frame] / n};
}

}  // namespace viomc::evaluation
