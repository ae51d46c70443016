#include "estimators/ekf/ekf_propagator.h"

#include "core/imu_integration.h"
#include "core/so3.h"

namespace viomc::estimators::ekf {

using core::kBa;
using core::kBg;
using core::kPos;
using core::kRot;
using core::kVel;
using core::Mat3;
using core::Vec3;

ImuTransition PropagateImu(core::NavState* x, const core::ImuSample& s, double dt,
                           const Vec3& gravity_s, const core::ImuNoiseDensities& noise,
                           const core::Kinematics* fej_start) {
  const Vec3 w = s.gyro - x->b_g;
  const Vec3 a = s.accel - x->b_a;
  const Vec3 phi = w * dt;
  const Mat3 R = x->R_sb;
  const Mat3 Jl = core::LeftJacobian(phi);
  const Mat3 G2 = core::Gamma2(phi);
  const double dt2 = dt * dt;

  ImuTransition tr;
  Mat15& F = tr.Phi;
  F.block<3, 3>(kRot, kRot) = core::Exp(phi).transpose();
  F.block<3, 3>(kRot, kBg) = -core::RightJacobian(phi) * dt;
  F.block<3, 3>(kVel, kRot) = -R * core::Hat(Jl * a) * dt;
  F.block<3, 3>(kVel, kBg) = -R * core::LeftJacobianApplyDerivative(phi, a) * dt2;
  F.block<3, 3>(kVel, kBa) = -R * Jl * dt;
  F.block<3, 3>(kPos, kRot) = -R * core::Hat(G2 * a) * dt2;
  F.block<3, 3>(kPos, kVel) = Mat3::Identity() * dt;
  F.block<3, 3>(kPos, kBg) = -R * core::Gamma2ApplyDerivative(phi, a) * dt2 * dt;
  F.block<3, 3>(kPos, kBa) = -R * G2 * dt2;

  const double var_g = noise.gyroscope_noise_density * noise.gyroscope_noise_density / dt;
  const double var_a = noise.accelerometer_noise_density * noise.accelerometer_noise_density / dt;
  // White noise acts on (dtheta, dT, dV) like a bias error, never on the bias states.
  Eigen::Matrix<double, 15, 3> Gg = Eigen::Matrix<double, 15, 3>::Zero(), Ga = Gg;
  Gg.topRows<9>() = F.block<9, 3>(0, kBg);
  Ga.topRows<9>() = F.block<9, 3>(0, kBa);
  tr.Q = var_g * Gg * Gg.transpose() + var_a * Ga * Ga.transpose();
  tr.Q.block<3, 3>(kBg, kBg) +=
      Mat3::Identity() * (noise.gyroscope_random_walk * noise.gyroscope_random_walk * dt);
  tr.Q.block<3, 3>(kBa, kBa) +=
      Mat3::Identity() * (noise.accelerometer_random_walk * noise.accelerometer_random_walk * dt);

  const core::Kinematics next =
      core::IntegrateImuStep({x->R_sb, x->T_sb, x->V_sb}, w, a, dt, gravity_s);
  if (fej_start) {
    const core::Kinematics& x0 = *fej_start;
    F.block<3, 3>(kRot, kRot) = next.R_sb.transpose() * x0.R_sb;
    F.block<3, 3>(kVel, kRot) = -core::Hat(next.V_sb - x0.V_sb - gravity_s * dt) * x0.R_sb;
    F.block<3, 3>(kPos, kRot) =
        -core::Hat(next.T_sb - x0.T_sb - x0.V_sb * dt - 0.5 * gravity_s * dt2) * x0.R_sb;
  }
  x->R_sb = next.R_sb;
  x->T_sb = next.T_sb;
  x->V_sb = next.V_sb;
  x->t_ns = s.t_ns + static_cast<int64_t>(dt * 1e9 + 0.5);
  return tr;
}

}  // namespace viomc::estimators::ekf
