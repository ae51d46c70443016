/// SO(3) and SE(3) on Eigen: exponential and logarithm maps, hat/vee, and the Jacobians of SO(3).
///
/// Written here because Sophus is not packaged in Debian (see third_party_notes.md).
/// Conventions (docs/design.md section 2):
///   Exp(phi + d) ~= Exp(phi) * Exp(Jr(phi) d)      right Jacobian Jr
///   Exp(phi + d) ~= Exp(Jl(phi) d) * Exp(phi)      left Jacobian  Jl(phi) = Jr(-phi) = R * Jr(phi)
///   Log(R * Exp(d)) ~= Log(R) + Jr^-1(Log R) d
/// Rotation error states are right perturbations R <- R * Exp(dtheta).
#pragma once

#include <Eigen/Core>

namespace viomc::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Skew-symmetric matrix of w: Hat(w) * v = w x v.
Mat3 Hat(const Vec3& w);

/// Inverse of Hat: the vector of a skew-symmetric matrix (the skew part of W if it is not one).
Vec3 Vee(const Mat3& W);

/// Rodrigues: Exp(phi) = I + sin(t)/t Phi + (1 - cos t)/t^2 Phi^2, t = |phi|, Phi = Hat(phi).
/// d_R_d_phi, if given, receives Jr(phi) (the right-perturbation derivative).
Mat3 Exp(const Vec3& phi, Mat3* d_R_d_phi = nullptr);

/// Log: SO(3) -> R^3 with |Log R| in [0, pi]; stable near 0 and near pi (through the quaternion).
/// d_phi_d_R, if given, receives Jr^-1(Log R): the derivative with respect to a right perturbation.
Vec3 Log(const Mat3& R, Mat3* d_phi_d_R = nullptr);

/// Right Jacobian Jr(phi) = I - (1 - cos t)/t^2 Phi + (t - sin t)/t^3 Phi^2.
Mat3 RightJacobian(const Vec3& phi);

/// Inverse right Jacobian (|phi| < 2 pi): Jr^-1(phi) = I + Phi/2 + (1 - (t/2) cot(t/2))/t^2 Phi^2.
Mat3 RightJacobianInverse(const Vec3& phi);

/// Left Jacobian Jl(phi) = Jr(-phi) = sum_n Phi^n / (n+1)!  (= (1/dt) int_0^dt Exp(phi s/dt) ds).
Mat3 LeftJacobian(const Vec3& phi);

/// Inverse left Jacobian Jl^-1(phi) = Jr^-1(-phi).
Mat3 LeftJacobianInverse(const Vec3& phi);

/// The double integral of Exp that exact constant-input IMU integration needs (imu_integration.h):
///   Gamma2(phi) = sum_n Phi^n / (n+2)!
///               = I/2 + (t - sin t)/t^3 Phi + (t^2 + 2 cos t - 2)/(2 t^4) Phi^2.
Mat3 Gamma2(const Vec3& phi);

/// d(Jl(phi) a)/d phi, the derivative of the left Jacobian applied to a fixed vector a (3x3).
Mat3 LeftJacobianApplyDerivative(const Vec3& phi, const Vec3& a);

/// d(Gamma2(phi) a)/d phi, the derivative of Gamma2 applied to a fixed vector a (3x3).
Mat3 Gamma2ApplyDerivative(const Vec3& phi, const Vec3& a);

/// Projects a nearly orthonormal matrix to the closest rotation (SVD), keeping det = +1.
Mat3 NearestRotation(const Mat3& M);

/// A rigid transform g_ab = (R_ab, T_ab): X_a = R_ab * X_b + T_ab. T is always a translation.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 T = Vec3::Zero();

  /// Composition by cancelling inner indices: g_ac = g_ab * g_bc.
  Pose operator*(const Pose& other) const { return {R * other.R, R * other.T + T}; }
  /// Maps a point of frame b into frame a.
  Vec3 operator*(const Vec3& X_b) const { return R * X_b + T; }
  /// g_ba = g_ab^-1.
  Pose Inverse() const { return {R.transpose(), -(R.transpose() * T)}; }
};

/// SE(3) exponential of the twist xi = (rho, phi): R = Exp(phi), T = Jl(phi) rho.
Pose ExpSE3(const Eigen::Matrix<double, 6, 1>& xi);

/// SE(3) logarithm, the inverse of ExpSE3: (rho, phi) with rho = Jl^-1(phi) T.
Eigen::Matrix<double, 6, 1> LogSE3(const Pose& g);

/// Rotation angle of R in radians, in [0, pi].
double RotationAngle(const Mat3& R);

}  // namespace viomc::core
