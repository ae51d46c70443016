/// Consistency of an estimator across Monte-Carlo trials: the per-frame state error, its NEES
/// under the estimator's own covariance, and the sample covariance of the errors across trials
/// from mergeable sufficient statistics.
///
/// State error (no alignment: every estimator starts at the truth), R, T, V the truth and
/// R_hat, T_hat, V_hat the estimate of R_sb, T_sb, V_sb:
///   e = (Log(R^T R_hat), T_hat - T, V_hat - V)  in R^9   (rad, m, m/s)
/// The estimator's error state d (core/types.h) has truth = estimate (+) d with
/// R = R_hat Exp(d_theta), so d_theta = Log(R_hat^T R) = -Log(R^T R_hat): e = -d block by block,
/// and the quadratic form e^T P^-1 e equals d^T P^-1 d.
///   NEES_pose  = e[0:6]^T P[0:6, 0:6]^-1 e[0:6]    (~ chi-square(6) when consistent)
///   NEES_state = e[0:9]^T P[0:9, 0:9]^-1 e[0:9]    (~ chi-square(9))
/// and per block, each ~ chi-square(its dimension): position e[3:6], velocity e[6:9], and the
/// rotation error in s, e_s = R_hat e[0:3] with covariance R_hat P[0:3, 0:3] R_hat^T, split into
/// roll/pitch (its x, y: 2 dof) and yaw (its z, about gravity, which is along -z of s: 1 dof).
///
/// Sample covariance at frame t over the N trials that reached it (the paper's eq., errors not
/// mean-centered):
///   Sigma(t) = 1/(N - 1) sum_n e_n(t) e_n(t)^T
/// kept as (N(t), S(t) = sum_n e_n e_n^T), so shards merge by adding both.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"

namespace viomc::evaluation {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

/// e of the file comment.
Vec9 StateError(const core::NavState& truth, const core::NavState& estimate);

/// e^T P^-1 e by a Cholesky factorization; NaN when P is not symmetric positive definite.
double MahalanobisSquared(const Eigen::VectorXd& e, const Eigen::MatrixXd& P);

/// NEES of one estimate (NaN where its covariance block is not positive definite).
struct Nees {
  double pose = 0.0;        ///< 6-dof rotation + position
  double state = 0.0;       ///< 9-dof rotation + position + velocity
  double roll_pitch = 0.0;  ///< 2 dof: the x, y components of the rotation error in s
  double yaw = 0.0;         ///< 1 dof: its z component
  double position = 0.0;    ///< 3 dof
  double velocity = 0.0;    ///< 3 dof
};

/// The NEES of the estimate (with its 15x15 covariance in NavBlock order) against the truth.
Nees ComputeNees(const core::NavState& truth, const core::NavEstimate& estimate);

/// Mergeable sums of the per-frame errors of many trials.
struct ErrorMomentSums {
  std::vector<int64_t> count;  ///< N(t): trials that reached frame t
  std::vector<Mat9> sum_eeT;   ///< S(t) = sum_n e_n(t) e_n(t)^T

  /// Number of frames held.
  size_t frames() const { return count.size(); }
  /// Adds one trial's errors, frame t = index (a trial may stop early).
  void Add(const std::vector<Vec9>& errors);
  /// Adds another set of sums frame by frame (the longer length wins).
  void Merge(const ErrorMomentSums& other);
  /// Sigma(t) = S(t) / (N(t) - 1); NaN when N(t) < 2.
  Mat9 Covariance(size_t frame) const;
  /// The mean over frames with N(t) >= 2 of Sigma(t) (Sigma-bar); NaN when there is none.
  Mat9 MeanSampleCovariance() const;
  /// ||Sigma(t)||_F per frame (NaN where N(t) < 2): the values of the "sample covariance" box plot.
  std::vector<double> FrobeniusNorms() const;
};

/// Mergeable per-frame sums of NEES over trials, for the average NEES and its band.
struct NeesSums {
  std::vector<int64_t> count;     ///< trials with a finite NEES at frame t
  std::vector<double> sum_pose;   ///< sum of NEES_pose
  std::vector<double> sum_state;  ///< sum of NEES_state

  /// Adds one trial's NEES per frame (non-finite values are skipped).
  void Add(const std::vector<Nees>& nees);
  /// Adds another set of sums frame by frame.
  void Merge(const NeesSums& other);
  /// The average NEES at a frame (NaN when no trial counted).
  Nees Average(size_t frame) const;
};

}  // namespace viomc::evaluation
