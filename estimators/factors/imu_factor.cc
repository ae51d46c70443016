#include "estimators/factors/imu_factor.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "estimators/factors/pose_manifold.h"

namespace viomc::estimators::factors {

using core::Mat3;
using core::Vec3;

Mat15 ImuResidualCovariance(const ImuPreintegration& p) {
  if (p.with_bias_walk()) return p.covariance_with_bias_walk();
  const core::ImuNoiseDensities& n = p.noise();
  Mat15 C = Mat15::Zero();
  C.topLeftCorner<9, 9>() = p.covariance();
  C.block<3, 3>(9, 9) =
      Mat3::Identity() * n.gyroscope_random_walk * n.gyroscope_random_walk * p.dt();
  C.block<3, 3>(12, 12) =
      Mat3::Identity() * n.accelerometer_random_walk * n.accelerometer_random_walk * p.dt();
  return C;
}

ImuFactor::ImuFactor(const ImuPreintegration& preintegration, const Vec3& gravity_s)
    : preintegration_(preintegration), gravity_s_(gravity_s) {
  Mat15 C = ImuResidualCovariance(preintegration_);
  // A floor keeps S finite for noise-free models: 1e-12 of the largest variance, or 1e-30.
  const double floor = std::max(1e-30, 1e-12 * C.diagonal().maxCoeff());
  C.diagonal().array() += floor;
  // C = L L^T, so C^-1 = L^-T L^-1 and S = L^-1.
  const Eigen::LLT<Mat15> llt(C);
  sqrt_information_ = llt.matrixL().solve(Mat15::Identity());
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const core::Pose g_i = GetPose(parameters[0]), g_j = GetPose(parameters[2]);
  const Eigen::Map<const Vec3> V_i(parameters[1]), b_g_i(parameters[1] + 3),
      b_a_i(parameters[1] + 6);
  const Eigen::Map<const Vec3> V_j(parameters[3]), b_g_j(parameters[3] + 3),
      b_a_j(parameters[3] + 6);
  const double Dt = preintegration_.dt();
  Mat3 dR;
  Vec3 dV, dP;
  preintegration_.Corrected(b_g_i, b_a_i, &dR, &dV, &dP);
  const Mat3 Rt_i = g_i.R.transpose();
  const Vec3 u_P = g_j.T - g_i.T - V_i * Dt - 0.5 * Dt * Dt * gravity_s_;
  const Vec3 u_V = V_j - V_i - gravity_s_ * Dt;

  Eigen::Matrix<double, 15, 1> r;
  const Vec3 r_R = core::Log(dR.transpose() * Rt_i * g_j.R);
  r.segment<3>(0) = r_R;
  r.segment<3>(3) = Rt_i * u_P - dP;
  r.segment<3>(6) = Rt_i * u_V - dV;
  r.segment<3>(9) = b_g_j - b_g_i;
  r.segment<3>(12) = b_a_j - b_a_i;
  Eigen::Map<Eigen::Matrix<double, 15, 1>> residuals_out(residuals);
  residuals_out = sqrt_information_ * r;
  if (!jacobians) return true;

  const Mat3 Jr_inv = core::RightJacobianInverse(r_R);
  const auto& J = preintegration_.bias_jacobian();
  if (jacobians[0]) {  // pose_i
    Eigen::Matrix<double, 15, 6> D = Eigen::Matrix<double, 15, 6>::Zero();
    D.block<3, 3>(0, 0) = -Jr_inv * g_j.R.transpose() * g_i.R;
    D.block<3, 3>(3, 0) = core::Hat(Rt_i * u_P);
    D.block<3, 3>(3, 3) = -Rt_i;
    D.block<3, 3>(6, 0) = core::Hat(Rt_i * u_V);
    TangentToAmbient<15>(sqrt_information_ * D, parameters[0], jacobians[0]);
  }
  if (jacobians[1]) {  // motion_i
    Eigen::Matrix<double, 15, 9> D = Eigen::Matrix<double, 15, 9>::Zero();
    const Vec3 db_g = b_g_i - preintegration_.b_g0();
    const Mat3 J_R_bg = J.block<3, 3>(0, 0);
    D.block<3, 3>(0, 3) =
        -Jr_inv * core::Exp(r_R).transpose() * core::RightJacobian(J_R_bg * db_g) * J_R_bg;
    D.block<3, 3>(3, 0) = -Rt_i * Dt;
    D.block<3, 6>(3, 3) = -J.block<3, 6>(3, 0);
    D.block<3, 3>(6, 0) = -Rt_i;
    D.block<3, 6>(6, 3) = -J.block<3, 6>(6, 0);
    D.block<6, 6>(9, 3) = -Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>> jacobian_out1(jacobians[1]);
    jacobian_out1 = sqrt_information_ * D;
  }
  if (jacobians[2]) {  // pose_j
    Eigen::Matrix<double, 15, 6> D = Eigen::Matrix<double, 15, 6>::Zero();
    D.block<3, 3>(0, 0) = Jr_inv;
    D.block<3, 3>(3, 3) = Rt_i;
    TangentToAmbient<15>(sqrt_information_ * D, parameters[2], jacobians[2]);
  }
  if (jacobians[3]) {  // motion_j
    Eigen::Matrix<double, 15, 9> D = Eigen::Matrix<double, 15, 9>::Zero();
    D.block<3, 3>(6, 0) = Rt_i;
    D.block<6, 6>(9, 3).setIdentity();
    Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>> jacobian_out3(jacobians[3]);
    jacobian_out3 = sqrt_information_ * D;
  }
  return true;
}

}  // namespace viomc::estimators::factors
