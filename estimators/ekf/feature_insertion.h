/// The joint insertion's sightings (docs/ekf.md): a candidate's pixels at poses in the state, its
/// Gauss-Newton estimate with those poses fixed, and the linearized system that the initializing
/// update (ekf_state.h InitializeLinear) takes.
///
/// Each view i is a body pose g_sbi in the state (the current pose or a clone), the feature
/// p = (x/z, y/z, log z) lives in the camera of its anchor group g_sbr, and
///   r_i = uv_i - pi(X_ci(p, g_sbr, g_sbi, g_bc))        (ekf_measurement.h)
///   r ~= H_x dx + H_f dp + n,  H_x nonzero in the columns of each view's pose, the anchor and
///   the extrinsics (a view at the anchor itself depends on p alone: its pose terms cancel).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/camera.h"
#include "core/so3.h"
#include "estimators/ekf/ekf_state.h"

namespace viomc::estimators::ekf {

/// One sighting at a pose in the state.
struct InsertionView {
  core::Pose g_sb;      ///< the body pose, the filter's estimate
  core::Pose g_sb_fej;  ///< its first estimate (Group::g_sb_fej, EkfState::imu_fej)
  int column = 0;       ///< its first column in P (core::kRot for the current pose)
  core::Vec2 uv = core::Vec2::Zero();
};

/// Levenberg-Marquardt on p over the views, every pose fixed; false when a view's point is not
/// in front of its camera (deeper than min_depth) at the start or the end.
bool RefineFeature(const std::vector<InsertionView>& views, const core::Pose& g_sbr,
                   const core::Pose& g_bc, const core::PinholeCamera& camera, double min_depth,
                   core::Vec3* p);

/// The stacked r (2m), H_x (2m x n, n = P's size, extrinsics at kExtrinsicsOffset) and H_f
/// (2m x 3) at p; false when a view's point is not in front of its camera. With
/// first_estimates, H_x and H_f are evaluated at the poses' first estimates (the views' and the
/// anchor's g_sb_fej), r always at their estimates.
bool LinearizeViews(const std::vector<InsertionView>& views, const Group& anchor,
                    const core::Pose& g_bc, const core::PinholeCamera& camera, double min_depth,
                    const core::Vec3& p, int n, bool first_estimates, Eigen::MatrixXd* H_x,
                    Eigen::Matrix<double, Eigen::Dynamic, 3>* H_f, Eigen::VectorXd* r);

}  // namespace viomc::estimators::ekf
