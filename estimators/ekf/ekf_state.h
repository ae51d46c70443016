/// The EKF's state and the covariance helpers that grow, shrink and correct it, as free
/// functions (after OpenVINS' StateHelper).
///
/// Error-state layout (columns of P):
///   [0, 15)   IMU: dtheta (R_sb <- R_sb Exp(dtheta)), dT_sb, dV_sb, db_g, db_a (core::NavBlock)
///   [15, 21)  extrinsics: dphi_bc (R_bc <- R_bc Exp(dphi_bc)), dT_bc
///   then per group 6: dtheta_r (R_sbr <- R_sbr Exp(dtheta_r)), dT_sbr, in the order of `groups`
///   then per feature 3: (x/z, y/z, log z) in the camera frame of its group, order of `features`
/// Groups come before features; indices are recomputed by Reindex() after every change.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/imu_integration.h"
#include "core/so3.h"
#include "core/types.h"

namespace viomc::estimators::ekf {

using core::Mat3;
using core::Vec3;

constexpr int kImuDim = 15;
constexpr int kExtrinsicsOffset = 15;
constexpr int kCoreDim = 21;
constexpr int kGroupDim = 6;
constexpr int kFeatureDim = 3;

/// A reference pose: the body pose g_sbr cloned into the state when features were attached.
struct Group {
  int64_t id = 0;
  core::Pose g_sb;      ///< g_sbr
  core::Pose g_sb_fej;  ///< g_sbr's first estimate: the current pose's when it was cloned
  int index = 0;        ///< first column in P
  int64_t frame = -1;   ///< the frame counter when it was cloned
  int64_t t_ns = 0;     ///< the time of the cloned pose
  bool window = false;  ///< a clone of the window: kept even without features
};

/// A feature in the state: p = (x/z, y/z, log z) of its point in the camera frame of its group.
struct Feature {
  int64_t track_id = 0;
  int64_t group_id = 0;
  Vec3 p = Vec3::Zero();
  int index = 0;  ///< first column in P
  int rejected_frames = 0;  ///< consecutive frames in which the gate rejected its measurement
};

/// Nominal state, reference groups, features, and the joint error covariance.
struct EkfState {
  core::NavState imu;
  /// The current pose and velocity's first estimate: as propagated, before this frame's
  /// corrections (first-estimate Jacobians, EkfOptions::first_estimate_jacobians).
  core::Kinematics imu_fej;
  core::Pose g_bc;
  std::vector<Group> groups;
  std::vector<Feature> features;
  Eigen::MatrixXd P;  ///< joint covariance, Dim() x Dim()

  int Dim() const {
    return kCoreDim + kGroupDim * int(groups.size()) + kFeatureDim * int(features.size());
  }
  /// The group with this id, or nullptr.
  const Group* FindGroup(int64_t id) const;
};

/// Recomputes the column indices of groups and features from their order.
void Reindex(EkfState* state);

/// Clones the current body pose (R_sb, T_sb) into a new group with id `id`, with its exact
/// covariance and cross-covariances (the clone's error equals the pose error); its first
/// estimate is the pose's (imu_fej).
void AddGroup(EkfState* state, int64_t id, int64_t frame = -1);

/// Appends a feature with covariance P_ff, uncorrelated with the rest of the state.
void AddFeature(EkfState* state, const Feature& feature, const Mat3& P_ff);

/// Appends features with covariances P_ff[j], uncorrelated with the rest of the state and each
/// other: one resize of P for the batch.
void AddFeatures(EkfState* state, const std::vector<Feature>& features,
                 const std::vector<Mat3>& P_ff);

/// Removes the features whose `remove` flag is set, and then every group left with no feature
/// that is not a window clone; drops their rows and columns of P (marginalization).
void RemoveFeatures(EkfState* state, const std::vector<char>& remove);

/// The initializing update of a new feature (after OpenVINS' StateHelper::initialize), for its
/// linearized sightings r = H_x dx + H_f df + n, n ~ N(0, s^2 I), with 2m rows (m >= 2 views),
/// dx the state's error (prior P) and df the feature's (no prior):
///   Q^T H_f = [H_f1; 0] (Householder QR),  Q^T H_x = [H_x1; H_x2],  Q^T r = [r1; r2]
///   gate:  d^2 = r2^T (H_x2 P H_x2^T + s^2 I)^-1 r2   ~ chi-square(2m - 3)
///   augment:  df = H_f1^-1 r1,  P_ff = H_f1^-1 (H_x1 P H_x1^T + s^2 I) H_f1^-T,
///             P_xf = -P H_x1^T H_f1^-T
///   then the EKF update with (H_x2, r2, s^2 I) of the augmented state [dx; df].
/// The bottom rows do not involve df and their noise is independent of the top rows' (Q is
/// orthogonal, the noise isotropic), so the result is the linear-Gaussian posterior of (dx, df).
/// The gate and the feature's variances come first from the columns H_x touches (the views' poses,
/// the anchor, the extrinsics); the (n + 3)^2 update is formed only for an accepted feature.
struct LinearInitialization {
  double d2 = 0.0;             ///< the gate's statistic
  int dof = 0;                 ///< 2m - 3
  double log_depth_var = 0.0;  ///< the feature's log-depth variance after the update
  bool accepted = false;       ///< d2 <= max_d2 and log_depth_var <= max_log_depth_var
  Eigen::VectorXd dx;          ///< if accepted: correction of [state; feature], size n + 3
  Eigen::MatrixXd P;           ///< if accepted: covariance of [state; feature], (n + 3)^2
};
LinearInitialization InitializeLinear(const Eigen::MatrixXd& P, const Eigen::MatrixXd& H_x,
                                      const Eigen::Matrix<double, Eigen::Dynamic, 3>& H_f,
                                      const Eigen::VectorXd& r, double sigma2,
                                      double max_d2 = INFINITY,
                                      double max_log_depth_var = INFINITY);

/// Appends `feature` (at its linearization point) with the result of InitializeLinear: the
/// augmented covariance replaces P and the correction is applied to state and feature.
void AddInitializedFeature(EkfState* state, const Feature& feature,
                           const LinearInitialization& init);

/// Applies an error-state correction dx (size Dim()) to the nominal state.
void ApplyCorrection(EkfState* state, const Eigen::VectorXd& dx);

/// Makes P exactly symmetric.
void Symmetrize(Eigen::MatrixXd* P);

/// The feature's point in s: X_s = R_sbr (R_bc X_cr + T_bc) + T_sbr, X_cr = e^w (x, y, 1).
Vec3 FeatureInWorld(const Feature& feature, const core::Pose& g_sbr, const core::Pose& g_bc);

}  // namespace viomc::estimators::ekf
