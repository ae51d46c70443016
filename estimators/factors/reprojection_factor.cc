#include "estimators/factors/reprojection_factor.h"

#include <algorithm>

#include "estimators/factors/pose_manifold.h"

namespace viomc::estimators::factors {

using core::Mat3;
using core::Vec3;

ReprojectionFactor::ReprojectionFactor(const core::Vec2& uv, double sigma_px,
                                       const core::PinholeCamera* camera, const core::Pose& g_bc)
    : uv_(uv), inv_sigma_(1.0 / sigma_px), camera_(camera), g_bc_(g_bc) {}

bool ReprojectionFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const core::Pose g_a = GetPose(parameters[0]), g_i = GetPose(parameters[1]);
  const double alpha = parameters[2][0], beta = parameters[2][1], rho = parameters[2][2];
  if (!(rho > 0.0)) return false;
  const Vec3 m(alpha, beta, 1.0);
  const Mat3& R_bc = g_bc_.R;
  const Vec3 p_a = R_bc * m + rho * g_bc_.T;
  const Mat3 Rt_i = g_i.R.transpose();
  const Vec3 w = Rt_i * (g_a.R * p_a + rho * (g_a.T - g_i.T));
  const Vec3 h = R_bc.transpose() * (w - rho * g_bc_.T);
  if (!(h.z() > 1e-9 * h.head<2>().norm())) return false;
  Eigen::Matrix<double, 2, 3> d_uv_d_h;
  const core::Vec2 uv = camera_->Project(h, jacobians ? &d_uv_d_h : nullptr);
  Eigen::Map<core::Vec2> residuals_out(residuals);
  residuals_out = inv_sigma_ * (uv - uv_);
  if (!jacobians) return true;
  const Eigen::Matrix<double, 2, 3> d_r_d_h = inv_sigma_ * d_uv_d_h;
  const Mat3 Rbc_t_Ri_t = R_bc.transpose() * Rt_i;
  if (jacobians[0]) {
    Eigen::Matrix<double, 2, 6> D;
    D.leftCols<3>() = -d_r_d_h * Rbc_t_Ri_t * g_a.R * core::Hat(p_a);
    D.rightCols<3>() = rho * d_r_d_h * Rbc_t_Ri_t;
    TangentToAmbient<2>(D, parameters[0], jacobians[0]);
  }
  if (jacobians[1]) {
    Eigen::Matrix<double, 2, 6> D;
    D.leftCols<3>() = d_r_d_h * R_bc.transpose() * core::Hat(w);
    D.rightCols<3>() = -rho * d_r_d_h * Rbc_t_Ri_t;
    TangentToAmbient<2>(D, parameters[1], jacobians[1]);
  }
  if (jacobians[2]) {
    Mat3 d_h_d_l;
    const Mat3 M = Rbc_t_Ri_t * g_a.R * R_bc;
    d_h_d_l.col(0) = M.col(0);
    d_h_d_l.col(1) = M.col(1);
    d_h_d_l.col(2) = R_bc.transpose() * (Rt_i * (g_a.R * g_bc_.T + g_a.T - g_i.T) - g_bc_.T);
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> jacobian_out2(jacobians[2]);
    jacobian_out2 = d_r_d_h * d_h_d_l;
  }
  return true;
}

FixedAnchorReprojectionFactor::FixedAnchorReprojectionFactor(const core::Vec2& uv, double sigma_px,
                                                             const core::PinholeCamera* camera,
                                                             const core::Pose& g_bc,
                                                             const double* pose_a)
    : factor_(uv, sigma_px, camera, g_bc) {
  std::copy_n(pose_a, 7, pose_a_);
}

bool FixedAnchorReprojectionFactor::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  const double* blocks[3] = {pose_a_, parameters[0], parameters[1]};
  double* full[3] = {nullptr, jacobians ? jacobians[0] : nullptr,
                     jacobians ? jacobians[1] : nullptr};
  return factor_.Evaluate(blocks, residuals, jacobians ? full : nullptr);
}

AnchorReprojectionFactor::AnchorReprojectionFactor(const core::Vec2& uv, double sigma_px,
                                                   const core::PinholeCamera* camera)
    : uv_(uv), inv_sigma_(1.0 / sigma_px), camera_(camera) {}

bool AnchorReprojectionFactor::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
  const double alpha = parameters[0][0], beta = parameters[0][1], rho = parameters[0][2];
  if (!(rho > 0.0)) return false;
  const core::Vec2 uv(camera_->fx * alpha + camera_->cx, camera_->fy * beta + camera_->cy);
  Eigen::Map<core::Vec2> residuals_out(residuals);
  residuals_out = inv_sigma_ * (uv - uv_);
  if (jacobians && jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[0]);
    J << inv_sigma_ * camera_->fx, 0, 0, 0, inv_sigma_ * camera_->fy, 0;
  }
  return true;
}

}  // namespace viomc::estimators::factors
