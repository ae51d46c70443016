/// Marginal covariances of every state of a trajectory problem (the full-batch smoother's
/// covariances, the Cramer-Rao bounds of experiments/cramer_rao.h) by eliminating its
/// variables in time order, the order in which the problem has the smallest fronts.
///
/// Problem: states x_0..x_{n-1} (15 each: pose tangent then V_sb, b_g, b_a, core::NavBlock order)
/// and points p_0..p_{m-1} (3 each, X_s), with Gauss-Newton information
///   H = sum_f w_f J_f^T J_f                                        (eq. batch_information)
/// of terms that each touch a few consecutive states (prior, IMU factors) or one state and one
/// point (a sighting, point_reprojection_factor.h). Point j is seen from frame first_j to last_j.
///
/// Elimination (eq. time_ordered_cholesky): H = L L^T, block columns of L in this order: at frame
/// k, after the terms of frame k are added, x_{k-1} and then the points whose last sighting is in
/// frame k. A dense matrix A holds the information of the live variables (x_{k-1}, x_k and the
/// points seen so far and still seen later); eliminating v (dimension d) with live rest S:
///   L_vv = chol(A_vv),  L_Sv = A_Sv L_vv^-T,  A_SS <- A_SS - L_Sv L_Sv^T
/// so the front is x_k plus the tracked points (hundreds of dimensions) where eliminating the
/// points first would leave the states coupled over a track's whole lifetime (up to 800 frames
/// here). Cost ~ frames * 15 * front^2.
///
/// Filtering marginal (eq. filtering_marginal): after frame k's eliminations A is the information
/// of (x_k, live points) from the terms up to frame k, so Cov(x_k | data up to k) is the x_k block
/// of A^-1.
///
/// Smoothing marginals (eq. selected_inverse, Takahashi's recursion): Z = H^-1 on the pattern of
/// L, from the last column back: for column v with rows S,
///   Z_Sv = -Z_SS L_Sv L_vv^-1,   Z_vv = L_vv^-T (L_vv^-1 - L_Sv^T Z_Sv)
/// where Z_SS is known because every variable of S was eliminated after v; Cov(x_k) = Z_kk.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/types.h"

namespace viomc::estimators::batch {

/// Dimension of a state: pose tangent (6) then motion (9), as core::NavCovariance.
constexpr int kStateDim = core::kNavDim;

/// A sighting's term: w J^T J over (pose tangent of state k, point).
struct PointTerm {
  int point = 0;
  Eigen::Matrix<double, 2, 6> d_r_d_pose = Eigen::Matrix<double, 2, 6>::Zero();
  Eigen::Matrix<double, 2, 3> d_r_d_point = Eigen::Matrix<double, 2, 3>::Zero();
  double weight = 1.0;  ///< robust-loss weight rho'
};

/// The terms whose latest state is frame k.
struct FrameTerms {
  /// Information over the states first_state..k (consecutive, 15 each), e.g. the IMU factor
  /// into k (first_state = k - 1) or a prior on x_0; 0x0 when none.
  int first_state = 0;
  Eigen::MatrixXd states_information;
  std::vector<PointTerm> points;  ///< sightings in frame k
};

/// What Marginals computes.
struct MarginalsResult {
  bool ok = false;  ///< false when a state block was not positive definite
  std::vector<core::NavCovariance> smoothed;  ///< Cov(x_k | all terms), every k (if asked)
  std::vector<core::NavCovariance> filtered;  ///< Cov(x_k | terms up to k), k in filter_frames
  int regularized_points = 0;  ///< points whose block needed a ridge to be eliminated
  int max_front = 0;           ///< largest live dimension
};

/// Eliminates the problem of `frames` states and the points with these [first, last] frames in
/// time order (file comment). terms(k, &t) fills frame k's terms (called once per k, in order;
/// a point's sightings must lie within its span). filter_frames: increasing frames whose
/// filtering marginal is wanted; smooth: compute every smoothing marginal.
MarginalsResult Marginals(int frames, const std::vector<std::pair<int, int>>& point_spans,
                          const std::function<void(int, FrameTerms*)>& terms,
                          const std::vector<int>& filter_frames, bool smooth);

}  // namespace viomc::estimators::batch
