/// IMU propagation of the EKF: the nominal state by the exact zero-order-hold integrator
/// (core/imu_integration.h) and the exact discrete transition of the error state.
///
/// With phi = (w_m - b_g) dt, a = a_m - b_a and R = R_sb before the step, the step is
///   R' = R Exp(phi),  V' = V + g dt + R Jl(phi) a dt,  T' = T + V dt + g dt^2/2 + R G2(phi) a dt^2
/// and its Jacobian with respect to the error state (dtheta, dT, dV, db_g, db_a) is
///   dtheta' = Exp(phi)^T dtheta - Jr(phi) dt db_g
///   dV'     = dV - R [Jl(phi) a]x dt dtheta - R d(Jl a)/dphi dt^2 db_g - R Jl(phi) dt db_a
///   dT'     = dT + dt dV - R [G2(phi) a]x dt^2 dtheta - R d(G2 a)/dphi dt^3 db_g
///             - R G2(phi) dt^2 db_a
/// White noise held over the tick (variance density^2 / dt, as the IMU delivers it) enters
/// exactly like a bias error, through the b_g and b_a columns of Phi; the bias random walk adds
/// density^2 dt to the bias block. So Q = G_g G_g^T s_g^2/dt + G_a G_a^T s_a^2/dt + diag(0, 0, 0,
/// s_bg^2 dt, s_ba^2 dt) with G_g, G_a those columns.
///
/// First-estimate Jacobians (FEJ, after OpenVINS' propagator): when the step starts from a state
/// that a correction moved away from its first estimate x0' = (R0', T0', V0') (the value before
/// the correction), the rotation columns are evaluated from x0' and the propagated end x1:
///   dtheta' = R_1^T R0' dtheta
///   dV'     = ... - [V_1 - V0' - g dt]x R0' dtheta
///   dT'     = ... - [T_1 - T0' - V0' dt - g dt^2/2]x R0' dtheta
/// which equal the blocks above when x0' is the start. They map the yaw direction about gravity at
/// x0', (R0'^T e_g, [e_g]x T0', [e_g]x V0'), exactly to the one at x1, so the filter's
/// unobservable directions stay those of its first estimates (Huang et al. 2010).
#pragma once

#include <Eigen/Core>

#include "core/imu_integration.h"
#include "core/imu_noise.h"
#include "core/types.h"

namespace viomc::estimators::ekf {

using Mat15 = Eigen::Matrix<double, 15, 15>;

/// The discrete transition of one IMU step.
struct ImuTransition {
  Mat15 Phi = Mat15::Identity();  ///< error-state transition
  Mat15 Q = Mat15::Zero();        ///< discrete process noise
};

/// Advances the nominal state x by one sample s held for dt seconds and returns the transition;
/// its rotation columns from fej_start when given (first-estimate Jacobians).
ImuTransition PropagateImu(core::NavState* x, const core::ImuSample& s, double dt,
                           const core::Vec3& gravity_s, const core::ImuNoiseDensities& noise,
                           const core::Kinematics* fej_start = nullptr);

}  // namespace viomc::estimators::ekf
