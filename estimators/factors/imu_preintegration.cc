#include "estimators/factors/imu_preintegration.h"

#include "core/time.h"

namespace viomc::estimators::factors {

using core::Mat3;
using core::Vec3;

std::vector<ImuStep> StepsBetween(const std::vector<core::ImuSample>& samples, int64_t t0_ns,
                                  int64_t t1_ns) {
  std::vector<ImuStep> steps;
  for (size_t k = 0; k < samples.size(); ++k) {
    const int64_t begin = std::max(samples[k].t_ns, t0_ns);
    const int64_t end = k + 1 < samples.size() ? std::min(samples[k + 1].t_ns, t1_ns) : t1_ns;
    if (end <= begin) continue;
    steps.push_back({samples[k].gyro, samples[k].accel, core::ToSeconds(end - begin)});
  }
  return steps;
}

ImuPreintegration::ImuPreintegration(const Vec3& b_g0, const Vec3& b_a0,
                                     const core::ImuNoiseDensities& noise, bool with_bias_walk)
    : b_g0_(b_g0), b_a0_(b_a0), noise_(noise), with_bias_walk_(with_bias_walk) {}

void ImuPreintegration::Reset() {
  dt_ = 0.0;
  dR_.setIdentity();
  dV_.setZero();
  dP_.setZero();
  covariance_.setZero();
  covariance15_.setZero();
  bias_jacobian_.setZero();
}

void ImuPreintegration::Integrate(const ImuStep& step) {
  if (!(step.dt > 0.0)) return;
  steps_.push_back(step);
  Step(step);
}

void ImuPreintegration::Integrate(const std::vector<ImuStep>& steps) {
  for (const ImuStep& s : steps) Integrate(s);
}

void ImuPreintegration::Reintegrate(const Vec3& b_g0, const Vec3& b_a0) {
  b_g0_ = b_g0;
  b_a0_ = b_a0;
  Reset();
  for (const ImuStep& s : steps_) Step(s);
}

void ImuPreintegration::Step(const ImuStep& step) {
  const double dt = step.dt, dt2 = dt * dt;
  const Vec3 w = step.gyro - b_g0_;
  const Vec3 a = step.accel - b_a0_;
  const Vec3 phi = w * dt;
  const Mat3 Jl = core::LeftJacobian(phi);
  const Mat3 G2 = core::Gamma2(phi);

  // Rows and columns in the order (d_theta, d_P, d_V).
  Mat9 A = Mat9::Identity();
  A.block<3, 3>(0, 0) = core::Exp(phi).transpose();
  A.block<3, 3>(3, 0) = -dR_ * core::Hat(G2 * a) * dt2;
  A.block<3, 3>(3, 6) = Mat3::Identity() * dt;
  A.block<3, 3>(6, 0) = -dR_ * core::Hat(Jl * a) * dt;
  Eigen::Matrix<double, 9, 6> B;
  B.block<3, 3>(0, 0) = -core::RightJacobian(phi) * dt;
  B.block<3, 3>(3, 0) = -dR_ * core::Gamma2ApplyDerivative(phi, a) * dt2 * dt;
  B.block<3, 3>(6, 0) = -dR_ * core::LeftJacobianApplyDerivative(phi, a) * dt2;
  B.block<3, 3>(0, 3).setZero();
  B.block<3, 3>(3, 3) = -dR_ * G2 * dt2;
  B.block<3, 3>(6, 3) = -dR_ * Jl * dt;

  const double var_g = noise_.gyroscope_noise_density * noise_.gyroscope_noise_density / dt;
  const double var_a = noise_.accelerometer_noise_density * noise_.accelerometer_noise_density / dt;
  covariance_ = A * covariance_ * A.transpose() +
                var_g * B.leftCols<3>() * B.leftCols<3>().transpose() +
                var_a * B.rightCols<3>() * B.rightCols<3>().transpose();
  if (with_bias_walk_) {
    // eq. preint_cov_walk: F = [A B; 0 I], the white noise on the deltas, the walk on eta.
    Mat15 F = Mat15::Identity();
    F.topLeftCorner<9, 9>() = A;
    F.topRightCorner<9, 6>() = B;
    covariance15_ = F * covariance15_ * F.transpose();
    covariance15_.topLeftCorner<9, 9>() += var_g * B.leftCols<3>() * B.leftCols<3>().transpose() +
                                           var_a * B.rightCols<3>() * B.rightCols<3>().transpose();
    covariance15_.diagonal().segment<3>(9).array() +=
        noise_.gyroscope_random_walk * noise_.gyroscope_random_walk * dt;
    covariance15_.diagonal().segment<3>(12).array() +=
        noise_.accelerometer_random_walk * noise_.accelerometer_random_walk * dt;
  }
  bias_jacobian_ = A * bias_jacobian_ + B;

  // The deltas last: the Jacobians above are taken at the state before the step.
  dP_ += dV_ * dt + dR_ * (G2 * a) * dt2;
  dV_ += dR_ * (Jl * a) * dt;
  dR_ = dR_ * core::Exp(phi);
  dt_ += dt;
}

void ImuPreintegration::Corrected(const Vec3& b_g, const Vec3& b_a, Mat3* dR, Vec3* dV,
                                  Vec3* dP) const {
  const Vec3 db_g = b_g - b_g0_, db_a = b_a - b_a0_;
  const auto& J = bias_jacobian_;
  *dR = dR_ * core::Exp(J.block<3, 3>(0, 0) * db_g);
  *dP = dP_ + J.block<3, 3>(3, 0) * db_g + J.block<3, 3>(3, 3) * db_a;
  *dV = dV_ + J.block<3, 3>(6, 0) * db_g + J.block<3, 3>(6, 3) * db_a;
}

core::NavState ImuPreintegration::Predict(const core::NavState& x_i, const Vec3& gravity_s) const {
  Mat3 dR;
  Vec3 dV, dP;
  Corrected(x_i.b_g, x_i.b_a, &dR, &dV, &dP);
  core::NavState x_j = x_i;
  x_j.t_ns = x_i.t_ns + core::ToNanoseconds(dt_);
  x_j.R_sb = core::NearestRotation(x_i.R_sb * dR);
  x_j.V_sb = x_i.V_sb + gravity_s * dt_ + x_i.R_sb * dV;
  x_j.T_sb = x_i.T_sb + x_i.V_sb * dt_ + 0.5 * dt_ * dt_ * gravity_s + x_i.R_sb * dP;
  return x_j;
}

}  // namespace viomc::estimators::factors
