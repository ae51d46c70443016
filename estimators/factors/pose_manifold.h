/// The pose manifold of the factor graphs: a body pose g_sb stored as 7 numbers (a unit Hamilton
/// quaternion q_sb in Eigen's x, y, z, w order, then T_sb) with a 6-dof right perturbation.
///
///   Plus (eq. pose_plus):   (q, T) [+] (d_theta, d_T) = (q * q(Exp(d_theta)), T + d_T)
///   Minus (eq. pose_minus): (q1, T1) [-] (q0, T0) = (Log(R0^T R1), T1 - T0)
/// so R <- R Exp(d_theta) as everywhere in viomc (docs/design.md section 2), and the tangent order
/// (rotation, translation) is that of core::NavBlock. The rotation is a right perturbation, which
/// ceres::EigenQuaternionManifold (a left one, q <- q(delta) * q) does not give.
///
/// Jacobians at x = (q, T), q = (v, w) with v the vector part:
///   PlusJacobian  (7x6) = [ 0.5 (w I + [v]x)   0 ;  -0.5 v^T   0 ;  0   I ]     (eq. plus_jac)
///   MinusJacobian (6x7) = [ 2 (w I - [v]x)  -2 v   0 ;  0  0  I ]            (eq. minus_jac)
/// and MinusJacobian * PlusJacobian = I for a unit q. The cost functions here compute
/// their Jacobians in the tangent space and report J_ambient = J_tangent * MinusJacobian, so
/// that J_ambient * PlusJacobian = J_tangent (what Ceres uses).
#pragma once

#include <ceres/manifold.h>

#include <Eigen/Core>

#include "core/so3.h"

namespace viomc::estimators::factors {

/// Ambient and tangent sizes of a pose block.
constexpr int kPoseAmbient = 7;
constexpr int kPoseTangent = 6;
/// Size of a motion block (V_sb, b_g, b_a).
constexpr int kMotionSize = 9;

/// The 7-number pose (q_sb xyzw, T_sb) with the right perturbation of the file comment.
class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseAmbient; }
  int TangentSize() const override { return kPoseTangent; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  /// The 6x7 MinusJacobian at x as a matrix (eq. minus_jac).
  static Eigen::Matrix<double, 6, 7> MinusJacobianAt(const double* x);
};

/// Writes R_sb (as a unit quaternion) and T_sb into a 7-number pose block.
void SetPose(const core::Mat3& R_sb, const core::Vec3& T_sb, double* pose);
/// The pose of a 7-number block (the quaternion is normalized first).
core::Pose GetPose(const double* pose);

/// Converts a Jacobian with respect to the pose tangent (rows x 6) into the ambient one
/// (rows x 7) at pose x, written row-major into `ambient` (Ceres' layout): tangent *
/// MinusJacobian without its zero blocks, i.e. the rotation columns through
/// [2 (w I - [v]x)  -2 v] and the translation columns as they are (eq. minus_jac).
template <int Rows>
void TangentToAmbient(const Eigen::Matrix<double, Rows, 6>& tangent, const double* x,
                      double* ambient) {
  const Eigen::Map<const core::Vec3> v(x);
  Eigen::Matrix<double, 3, 4> Q;
  Q.leftCols<3>() = 2.0 * (x[3] * core::Mat3::Identity() - core::Hat(v));
  Q.col(3) = -2.0 * v;
  Eigen::Map<Eigen::Matrix<double, Rows, 7, Eigen::RowMajor>> out(ambient);
  out.template leftCols<4>().noalias() = tangent.template leftCols<3>() * Q;
  out.template rightCols<3>() = tangent.template rightCols<3>();
}

}  // namespace viomc::estimators::factors
