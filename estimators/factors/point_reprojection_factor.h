/// The pixel residual of a landmark stored as a point X_s in the spatial frame (the full-batch
/// smoother's and the Cramer-Rao bound's landmarks; estimators/batch/).
///
/// Unlike the anchored inverse-depth residuals of reprojection_factor.h, a sighting reads only the
/// observing pose and the point, so a landmark couples no pose other than those that see it: the
/// time-ordered elimination of estimators/batch/time_ordered_marginals.h needs that. With the body
/// pose g_i = (R_i, T_i) and the extrinsics g_bc = (R_bc, T_bc) (known, fixed):
///   X_c = R_bc^T (R_i^T (X_s - T_i) - T_bc)          X in camera i
///   r   = (pi(X_c) - uv) / sigma                      (eq. point_residual)
/// with sigma the pixel sigma. Tangent Jacobians (right perturbation R_i <- R_i Exp(phi)), with
/// X_b = R_i^T (X_s - T_i):
///   d X_c / d phi_i = R_bc^T [X_b]x    d X_c / d T_i = -R_bc^T R_i^T    d X_c / d X_s = R_bc^T
///   R_i^T
/// and d r / d . = (1 / sigma) d pi / d X_c d X_c / d . . A point behind the camera
/// (X_c.z <= 0) makes Evaluate return false.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/so3.h"

namespace viomc::estimators::factors {

/// Tangent Jacobians of PointReprojectionFactor's residual (file comment).
struct PointSightingJacobian {
  Eigen::Matrix<double, 2, 6> d_r_d_pose;   ///< (d phi_i, d T_i)
  Eigen::Matrix<double, 2, 3> d_r_d_point;  ///< d X_s
};

/// The residual of a sighting of a point: parameters pose_i (7), point X_s (3).
class PointReprojectionFactor final : public ceres::SizedCostFunction<2, 7, 3> {
 public:
  /// camera is not owned and must outlive the factor.
  PointReprojectionFactor(const core::Vec2& uv, double sigma_px, const core::PinholeCamera* camera,
                          const core::Pose& g_bc);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  /// The residual and its tangent Jacobians at pose g_i and point X_s; false behind the camera.
  bool Linearize(const core::Pose& g_i, const core::Vec3& X_s, core::Vec2* residual,
                 PointSightingJacobian* jacobian) const;

 private:
  core::Vec2 uv_;
  double inv_sigma_;
  const core::PinholeCamera* camera_;
  core::Pose g_bc_;
};

}  // namespace viomc::estimators::factors
