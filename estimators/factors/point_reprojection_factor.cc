#include "estimators/factors/point_reprojection_factor.h"

#include "estimators/factors/pose_manifold.h"

namespace viomc::estimators::factors {

PointReprojectionFactor::PointReprojectionFactor(const core::Vec2& uv, double sigma_px,
                                                 const core::PinholeCamera* camera,
                                                 const core::Pose& g_bc)
    : uv_(uv), inv_sigma_(1.0 / sigma_px), camera_(camera), g_bc_(g_bc) {}

bool PointReprojectionFactor::Linearize(const core::Pose& g_i, const core::Vec3& X_s,
                                        core::Vec2* residual,
                                        PointSightingJacobian* jacobian) const {
  const core::Mat3 Rt_i = g_i.R.transpose();
  const core::Vec3 X_b = Rt_i * (X_s - g_i.T);
  const core::Vec3 X_c = g_bc_.R.transpose() * (X_b - g_bc_.T);
  if (!(X_c.z() > 1e-9 * X_c.head<2>().norm()) || !(X_c.z() > 0.0)) return false;
  Eigen::Matrix<double, 2, 3> d_uv_d_X_c;
  *residual = inv_sigma_ * (camera_->Project(X_c, jacobian ? &d_uv_d_X_c : nullptr) - uv_);
  if (!jacobian) return true;
  const Eigen::Matrix<double, 2, 3> d_r_d_X_b = inv_sigma_ * d_uv_d_X_c * g_bc_.R.transpose();
  jacobian->d_r_d_pose.leftCols<3>() = d_r_d_X_b * core::Hat(X_b);
  jacobian->d_r_d_point = d_r_d_X_b * Rt_i;
  jacobian->d_r_d_pose.rightCols<3>() = -jacobian->d_r_d_point;
  return true;
}

bool PointReprojectionFactor::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const bool want = jacobians && (jacobians[0] || jacobians[1]);
  PointSightingJacobian J;
  core::Vec2 r;
  if (!Linearize(GetPose(parameters[0]), Eigen::Map<const core::Vec3>(parameters[1]), &r,
                 want ? &J : nullptr)) {
    return false;
  }
  Eigen::Map<core::Vec2> residuals_out(residuals);
  residuals_out = r;
  if (!want) return true;
  if (jacobians[0]) TangentToAmbient<2>(J.d_r_d_pose, parameters[0], jacobians[0]);
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> point_out(jacobians[1]);
    point_out = J.d_r_d_point;
  }
  return true;
}

}  // namespace viomc::estimators::factors
