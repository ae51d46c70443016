/// The IMU factor between consecutive states i and j: the preintegrated measurement
/// (imu_preintegration.h) and the bias random walk, in one 15-dof residual.
///
/// Parameters: pose_i (q_sb, T_sb; 7), motion_i (V_sb, b_g, b_a; 9), pose_j, motion_j. With the
/// first-order corrected deltas (dR, dV, dP) at b_i = (b_g_i, b_a_i) and Dt the interval:
///   r_R  = Log(dR^T R_i^T R_j)                                           (eq. imu_r_rot)
///   r_P  = R_i^T (T_j - T_i - V_i Dt - gravity_s Dt^2 / 2) - dP          (eq. imu_r_pos)
///   r_V  = R_i^T (V_j - V_i - gravity_s Dt) - dV                          (eq. imu_r_vel)
///   r_bg = b_g_j - b_g_i,  r_ba = b_a_j - b_a_i                          (eq. imu_r_bias)
/// whitened as S r with S^T S = C^-1, C = blockdiag(Sigma_preint, s_bg^2 Dt I, s_ba^2 Dt I): the
/// bias walk over Dt has variance density^2 Dt (docs/design.md section 3). When the
/// preintegration was made with_bias_walk, C is its Sigma15 instead (imu_preintegration.h, eq.
/// preint_cov_walk): the walk inside the interval also spreads the deltas and correlates them
/// with r_b. Only S changes; the residual and its Jacobians below are the same.
///
/// Tangent Jacobians (right perturbations R <- R Exp(phi); Jr^-1 = Jr^-1(r_R)), with
/// u_P = T_j - T_i - V_i Dt - gravity_s Dt^2 / 2 and u_V = V_j - V_i - gravity_s Dt:
///   d r_R / d phi_i = -Jr^-1 R_j^T R_i        d r_R / d phi_j = Jr^-1
///   d r_R / d b_g_i = -Jr^-1 Exp(r_R)^T Jr(J_R_bg db_g) J_R_bg
///   d r_P / d phi_i = [R_i^T u_P]x   d r_P / d T_i = -R_i^T   d r_P / d T_j = R_i^T
///   d r_P / d V_i   = -R_i^T Dt      d r_P / d b_i = -(J_P_bg, J_P_ba)
///   d r_V / d phi_i = [R_i^T u_V]x   d r_V / d V_i = -R_i^T   d r_V / d V_j = R_i^T
///   d r_V / d b_i   = -(J_V_bg, J_V_ba)
///   d r_b / d b_i   = -I             d r_b / d b_j = I
/// Pose Jacobians are reported in the ambient space through pose_manifold.h's TangentToAmbient.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "estimators/factors/imu_preintegration.h"

namespace viomc::estimators::factors {

/// The 15-dof IMU residual of the file comment.
class ImuFactor final : public ceres::SizedCostFunction<15, 7, 9, 7, 9> {
 public:
  /// Keeps a copy of the preintegration; gravity_s in m/s^2.
  ImuFactor(const ImuPreintegration& preintegration, const core::Vec3& gravity_s);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  /// S, the square root of the information matrix (S^T S = Sigma^-1).
  const Mat15& sqrt_information() const { return sqrt_information_; }
  const ImuPreintegration& preintegration() const { return preintegration_; }

 private:
  ImuPreintegration preintegration_;
  core::Vec3 gravity_s_;
  Mat15 sqrt_information_;
};

/// The 15x15 covariance C of the unwhitened residual of ImuFactor for this preintegration.
Mat15 ImuResidualCovariance(const ImuPreintegration& preintegration);

}  // namespace viomc::estimators::factors
