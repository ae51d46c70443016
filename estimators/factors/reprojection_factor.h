/// Pixel residuals of an inverse-depth landmark anchored in the camera of one frame (in the
/// smoother, the landmark's first window frame).
///
/// Landmark l = (alpha, beta, rho): the point (alpha, beta, 1) / rho in the anchor camera a, as in
/// estimators/triangulation.h. Body poses g_a = (R_a, T_a) of the anchor and g_i of the observing
/// frame, extrinsics g_bc = (R_bc, T_bc) (known, fixed). Every quantity below is scaled by rho,
/// which the pinhole projection ignores, so that rho = 0 (a point at infinity) stays regular:
///   m   = (alpha, beta, 1)
///   p_a = R_bc m + rho T_bc                          rho X in the anchor body
///   w   = R_i^T (R_a p_a + rho (T_a - T_i))          rho X in body i
///   h   = R_bc^T (w - rho T_bc)                       rho X in camera i
///   r   = (pi(h) - uv) / sigma                        (eq. reproj_residual)
/// with sigma = assumed_sigma_px. Tangent Jacobians of h (right perturbations):
///   d h / d phi_a = -R_bc^T R_i^T R_a [p_a]x     d h / d T_a = rho R_bc^T R_i^T
///   d h / d phi_i = R_bc^T [w]x                  d h / d T_i = -rho R_bc^T R_i^T
///   d h / d alpha = R_bc^T R_i^T R_a R_bc e_x    d h / d beta = ... e_y
///   d h / d rho   = R_bc^T (R_i^T (R_a T_bc + T_a - T_i) - T_bc)        (eq. reproj_jac)
/// and d r / d . = (1 / sigma) d pi / d h (h) d h / d . . In the anchor frame itself h = m and
/// the residual depends on the landmark alone (AnchorReprojectionFactor). A point behind the
/// camera (h.z <= 0) or with rho <= 0 makes Evaluate return false.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/so3.h"

namespace viomc::estimators::factors {

/// The residual of a sighting in a frame other than the anchor: parameters pose_a (7),
/// pose_i (7), landmark (3).
class ReprojectionFactor final : public ceres::SizedCostFunction<2, 7, 7, 3> {
 public:
  ReprojectionFactor(const core::Vec2& uv, double sigma_px, const core::PinholeCamera* camera,
                     const core::Pose& g_bc);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  core::Vec2 uv_;
  double inv_sigma_;
  const core::PinholeCamera* camera_;
  core::Pose g_bc_;
};

/// The residual of a sighting of a landmark anchored in a constant pose g_a (a copy of the pose
/// of its first window frame, kept for the landmark's life: swf.h, "Landmarks in the prior"):
/// ReprojectionFactor's residual and Jacobians with pose_a held at that copy; parameters pose_i
/// (7), landmark (3).
class FixedAnchorReprojectionFactor final : public ceres::SizedCostFunction<2, 7, 3> {
 public:
  /// pose_a: the anchor's 7-number pose block, copied.
  FixedAnchorReprojectionFactor(const core::Vec2& uv, double sigma_px,
                                const core::PinholeCamera* camera, const core::Pose& g_bc,
                                const double* pose_a);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ReprojectionFactor factor_;
  double pose_a_[7];
};

/// The residual of the sighting in the anchor frame: parameter landmark (3).
class AnchorReprojectionFactor final : public ceres::SizedCostFunction<2, 3> {
 public:
  AnchorReprojectionFactor(const core::Vec2& uv, double sigma_px,
                           const core::PinholeCamera* camera);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  core::Vec2 uv_;
  double inv_sigma_;
  const core::PinholeCamera* camera_;
};

}  // namespace viomc::estimators::factors
