#include "estimators/factors/pose_manifold.h"

#include <Eigen/Geometry>
#include <cmath>

namespace viomc::estimators::factors {

using core::Mat3;
using core::Vec3;

namespace {

/// Unit quaternion of the rotation Exp(phi).
Eigen::Quaterniond QuaternionExp(const Vec3& phi) {
  const double theta = phi.norm();
  // sin(theta / 2) / theta, by its series below 1e-4 (error < 1e-17).
  const double s = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(0.5 * theta) / theta;
  Eigen::Quaterniond q;
  q.w() = std::cos(0.5 * theta);
  q.vec() = s * phi;
  return q;
}

/// Log of a unit quaternion: the rotation vector in the ball |phi| <= pi.
Vec3 QuaternionLog(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-8) return (2.0 / q.w()) * q.vec();  // theta / s = 2 / w (1 + O(s^2))
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Map<const Vec3> T(x + 4), d_theta(delta), d_T(delta + 3);
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta);
  Eigen::Map<Vec3> T_out(x_plus_delta + 4);
  q_out = (q * QuaternionExp(d_theta)).normalized();
  T_out = T + d_T;
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Vec3> v(x);
  const double w = x[3];
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.block<3, 3>(0, 0) = 0.5 * (w * Mat3::Identity() + core::Hat(v));
  J.block<1, 3>(3, 0) = -0.5 * v.transpose();
  J.block<3, 3>(4, 3).setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Quaterniond> q_y(y), q_x(x);
  Eigen::Map<Vec3> y_minus_x_out(y_minus_x);
  y_minus_x_out = QuaternionLog(q_x.conjugate() * q_y);
  Eigen::Map<Vec3>(y_minus_x + 3) = Eigen::Map<const Vec3>(y + 4) - Eigen::Map<const Vec3>(x + 4);
  return true;
}

Eigen::Matrix<double, 6, 7> PoseManifold::MinusJacobianAt(const double* x) {
  const Eigen::Map<const Vec3> v(x);
  const double w = x[3];
  Eigen::Matrix<double, 6, 7> J = Eigen::Matrix<double, 6, 7>::Zero();
  J.block<3, 3>(0, 0) = 2.0 * (w * Mat3::Identity() - core::Hat(v));
  J.block<3, 1>(0, 3) = -2.0 * v;
  J.block<3, 3>(3, 4).setIdentity();
  return J;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> jacobian_out(jacobian);
  jacobian_out = MinusJacobianAt(x);
  return true;
}

void SetPose(const Mat3& R_sb, const Vec3& T_sb, double* pose) {
  Eigen::Map<Eigen::Quaterniond> pose_out(pose);
  pose_out = Eigen::Quaterniond(R_sb).normalized();
  Eigen::Map<Vec3>(pose + 4) = T_sb;
}

core::Pose GetPose(const double* pose) {
  core::Pose g;
  g.R = Eigen::Map<const Eigen::Quaterniond>(pose).normalized().toRotationMatrix();
  g.T = Eigen::Map<const Vec3>(pose + 4);
  return g;
}

}  // namespace viomc::estimators::factors
