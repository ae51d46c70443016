/// On-manifold IMU preintegration (after C. Forster, L. Carlone, F. Dellaert, D. Scaramuzza,
/// "On-manifold preintegration for real-time visual-inertial odometry", IEEE T-RO 2017), with
/// the exact zero-order-hold step of core/imu_integration.h instead of Euler steps.
///
/// Between states i and j, each held sample k (body rate w_k, specific force a_k, duration dt_k)
/// with the linearization biases (b_g0, b_a0) gives phi = (w_k - b_g0) dt_k, a = a_k - b_a0 and
///   dP <- dP + dV dt_k + dR Gamma2(phi) a dt_k^2                       (eq. preint_p)
///   dV <- dV + dR Jl(phi) a dt_k                                        (eq. preint_v)
///   dR <- dR Exp(phi)                                                   (eq. preint_r)
/// so that, exactly as the integrator, with Dt = sum dt_k:
///   R_j = R_i dR,  V_j = V_i + gravity_s Dt + R_i dV,
///   T_j = T_i + V_i Dt + gravity_s Dt^2 / 2 + R_i dP                    (eq. preint_predict)
///
/// Error state e = (d_theta, d_P, d_V) (dR <- dR Exp(d_theta); core::NavBlock's order). One step
/// maps it by e <- A e + B_g n_g + B_a n_a (eq. preint_error), the same exact transition as the
/// EKF's (ekf_propagator.h) with R = dR and no gravity:
///   A   = [ Exp(phi)^T                0   0      ]
///         [ -dR [Gamma2(phi) a]x dt^2  I   I dt   ]
///         [ -dR [Jl(phi) a]x dt        0   I      ]
///   B_g = [ -Jr(phi) dt ;  -dR d(Gamma2 a)/dphi dt^3 ;  -dR d(Jl a)/dphi dt^2 ]   (d e / d b_g)
///   B_a = [ 0 ;            -dR Gamma2(phi) dt^2 ;       -dR Jl(phi) dt ]          (d e / d b_a)
/// White noise held over the step has variance density^2 / dt_k per axis (docs/design.md section
/// 3), so
///   Sigma <- A Sigma A^T + B_g B_g^T s_g^2 / dt_k + B_a B_a^T s_a^2 / dt_k   (eq. preint_cov)
/// and the bias Jacobians J = d e / d(b_g, b_a) (9x6) follow J <- A J + [B_g B_a] (eq. preint_jac).
///
/// Bias random walk inside the interval (with_bias_walk; eq. preint_cov_walk). The residual of
/// imu_factor.h holds the bias at b_i over the whole interval, while the simulator's bias walks
/// from tick to tick: sample k of the interval carries b_i + eta_k with eta_0 = 0 and
/// eta_k+1 = eta_k + w_k, w_k ~ N(0, diag(s_wg^2, s_wa^2) dt_k) (simulation/imu.h). A bias
/// offset eta during a step enters the deltas like a change of the linearization bias (the
/// B_g, B_a above), so the residual at the truth, z = (e, eta) with e = r_(R,P,V) and
/// eta = r_b = b_j - b_i, follows
///   z <- F z + [B_g n_g + B_a n_a; 0] + [0; w_k],   F = [ A  B ]   (B = [B_g B_a], 9x6)
///                                                       [ 0  I ]
///   Sigma15 <- F Sigma15 F^T + blockdiag(B_g B_g^T s_g^2 / dt_k + B_a B_a^T s_a^2 / dt_k,
///                                        diag(s_wg^2, s_wa^2) dt_k)
/// (the walk increment of step k acts from step k + 1 on, as in the simulator). Its top-left 9x9
/// is Sigma plus the walk's share of the deltas (the velocity term ~ s_wa^2 Dt^3 / 3), its
/// bottom-right 6x6 the walk over Dt, and the off-diagonal block the cross-terms
/// (~ s_wa^2 Dt^2 / 2 between velocity and accelerometer bias). Without it, the residual's
/// covariance is blockdiag(Sigma, walk over Dt) (imu_factor.h's ImuResidualCovariance).
///
/// First-order bias correction (eq. bias_correction), with db = b - b0:
///   dR(b) = dR Exp(J_R_bg db_g),  dV(b) = dV + J_V_bg db_g + J_V_ba db_a,
///   dP(b) = dP + J_P_bg db_g + J_P_ba db_a;
/// when the bias moves far from b0 the interval is re-integrated from its stored samples.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/imu_integration.h"
#include "core/imu_noise.h"
#include "core/so3.h"
#include "core/types.h"

namespace viomc::estimators::factors {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat15 = Eigen::Matrix<double, 15, 15>;

/// One held IMU sample: rates measured by the IMU and how long they were held.
struct ImuStep {
  core::Vec3 gyro = core::Vec3::Zero();   ///< rad/s
  core::Vec3 accel = core::Vec3::Zero();  ///< m/s^2
  double dt = 0.0;                        ///< s, > 0
};

/// The held samples that cover [t0_ns, t1_ns): each sample holds until the next one (the last
/// one until t1_ns); samples must be in time order and the first must not be after t0_ns.
std::vector<ImuStep> StepsBetween(const std::vector<core::ImuSample>& samples, int64_t t0_ns,
                                  int64_t t1_ns);

/// The preintegrated IMU measurement between two states (file comment).
class ImuPreintegration {
 public:
  /// with_bias_walk: also propagate covariance_with_bias_walk() (eq. preint_cov_walk).
  ImuPreintegration(const core::Vec3& b_g0, const core::Vec3& b_a0,
                    const core::ImuNoiseDensities& noise, bool with_bias_walk = false);

  /// Appends one held sample (eq. preint_p .. preint_jac); dt <= 0 is ignored.
  void Integrate(const ImuStep& step);
  /// Appends several.
  void Integrate(const std::vector<ImuStep>& steps);
  /// Integrates the stored samples again about new linearization biases.
  void Reintegrate(const core::Vec3& b_g0, const core::Vec3& b_a0);

  /// The first-order corrected deltas at biases (b_g, b_a) (eq. bias_correction).
  void Corrected(const core::Vec3& b_g, const core::Vec3& b_a, core::Mat3* dR, core::Vec3* dV,
                 core::Vec3* dP) const;
  /// State j predicted from state i (eq. preint_predict), with i's biases and the correction.
  core::NavState Predict(const core::NavState& x_i, const core::Vec3& gravity_s) const;

  double dt() const { return dt_; }                       ///< Dt, s
  const core::Mat3& dR() const { return dR_; }            ///< at the linearization biases
  const core::Vec3& dV() const { return dV_; }            ///< m/s
  const core::Vec3& dP() const { return dP_; }            ///< m
  const Mat9& covariance() const { return covariance_; }  ///< of (d_theta, d_P, d_V)
  bool with_bias_walk() const { return with_bias_walk_; }
  /// Of (d_theta, d_P, d_V, b_g_j - b_g_i, b_a_j - b_a_i) with the walk inside the interval (eq.
  /// preint_cov_walk); zero unless with_bias_walk.
  const Mat15& covariance_with_bias_walk() const { return covariance15_; }
  /// d(d_theta, d_P, d_V) / d(b_g, b_a) (eq. preint_jac).
  const Eigen::Matrix<double, 9, 6>& bias_jacobian() const { return bias_jacobian_; }
  const core::Vec3& b_g0() const { return b_g0_; }
  const core::Vec3& b_a0() const { return b_a0_; }
  const std::vector<ImuStep>& steps() const { return steps_; }
  const core::ImuNoiseDensities& noise() const { return noise_; }

 private:
  void Reset();
  void Step(const ImuStep& step);

  core::Vec3 b_g0_, b_a0_;
  core::ImuNoiseDensities noise_;
  bool with_bias_walk_ = false;
  std::vector<ImuStep> steps_;
  double dt_ = 0.0;
  core::Mat3 dR_ = core::Mat3::Identity();
  core::Vec3 dV_ = core::Vec3::Zero();
  core::Vec3 dP_ = core::Vec3::Zero();
  Mat9 covariance_ = Mat9::Zero();
  Mat15 covariance15_ = Mat15::Zero();
  Eigen::Matrix<double, 9, 6> bias_jacobian_ = Eigen::Matrix<double, 9, 6>::Zero();
};

}  // namespace viomc::estimators::factors
