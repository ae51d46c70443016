#include "core/so3.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace viomc::core {
namespace {

/// Below this angle (rad) the coefficients a..d use their Taylor series (six terms, truncation
/// below t^12/13! ~ 1e-17): the closed form of d = (t^2 + 2 cos t - 2)/(2 t^4) loses ~ eps/t^4
/// to cancellation, 3e-13 relative at t = 0.25 but 3e-7 at t = 0.01.
constexpr double kSmallAngle = 0.25;
/// Below this angle Jr^-1 uses its series; its closed form cancels only like eps/t^2.
constexpr double kSmallAngleInverse = 1e-2;

/// sum_{n>=0} (-1)^n t^(2n) / (2n + k)!  for small t (k = 1..4), six terms.
double SeriesCoefficient(double t2, int k) {
  double factorial = 1.0;
  for (int i = 2; i <= k; ++i) factorial *= i;
  double term = 1.0 / factorial;
  double sum = term;
  for (int n = 1; n <= 5; ++n) {
    term *= -t2 / ((2 * n + k - 1) * (2 * n + k));
    sum += term;
  }
  return sum;
}

/// sin(t)/t, (1 - cos t)/t^2, (t - sin t)/t^3, (t^2 + 2 cos t - 2)/(2 t^4).
struct Coefficients {
  double a, b, c, d;
};

Coefficients CoefficientsOf(double t) {
  const double t2 = t * t;
  if (t < kSmallAngle) {
    return {SeriesCoefficient(t2, 1), SeriesCoefficient(t2, 2), SeriesCoefficient(t2, 3),
            SeriesCoefficient(t2, 4)};
  }
  const double s = std::sin(t), c = std::cos(t);
  return {s / t, (1.0 - c) / t2, (t - s) / (t2 * t), (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2)};
}

/// f_k'(t) / t for f_k(t) = sum_n (-1)^n t^(2n) / (2n + k)!, i.e. sum_{n>=1} (-1)^n 2n t^(2n-2) /
/// (2n + k)!, for k = 2, 3, 4 (b, c, d of CoefficientsOf): series below kSmallAngle, else closed.
double CoefficientDerivativeOverT(double t, int k) {
  const double t2 = t * t;
  if (t < kSmallAngle) {
    double factorial = 1.0;
    for (int i = 2; i <= k + 2; ++i) factorial *= i;  // (2 + k)!
    double power = 1.0, sum = 0.0;
    for (int n = 1; n <= 6; ++n) {
      if (n > 1) factorial *= (2 * n + k - 1) * (2 * n + k);
      sum += ((n % 2) ? -1.0 : 1.0) * 2.0 * n * power / factorial;
      power *= t2;
    }
    return sum;
  }
  const double s = std::sin(t), c = std::cos(t);
  switch (k) {
    case 2:
      return (t * s - 2.0 * (1.0 - c)) / (t2 * t2);
    case 3:
      return (t * (1.0 - c) - 3.0 * (t - s)) / (t2 * t2 * t);
    default:
      return (t * (t - s) - 2.0 * (t2 + 2.0 * c - 2.0)) / (t2 * t2 * t2);
  }
}

/// d/dphi [f(|phi|) phi x a] + d/dphi [g(|phi|) phi x (phi x a)] for coefficient indices kf, kg.
Mat3 ApplyDerivative(const Vec3& phi, const Vec3& a, double f, double g, int kf, int kg) {
  const double t = phi.norm();
  const Vec3 pa = phi.cross(a);
  const Vec3 ppa = phi.cross(pa);
  // d(phi x a)/dphi = -Hat(a); d(phi x (phi x a))/dphi = (phi . a) I + phi a^T - 2 a phi^T.
  const Mat3 d_ppa =
      phi.dot(a) * Mat3::Identity() + phi * a.transpose() - 2.0 * a * phi.transpose();
  return pa * (CoefficientDerivativeOverT(t, kf) * phi.transpose()) - f * Hat(a) +
         ppa * (CoefficientDerivativeOverT(t, kg) * phi.transpose()) + g * d_ppa;
}

}  // namespace

Mat3 LeftJacobianApplyDerivative(const Vec3& phi, const Vec3& a) {
  // Jl(phi) a = a + b(t) phi x a + c(t) phi x (phi x a).
  const Coefficients k = CoefficientsOf(phi.norm());
  return ApplyDerivative(phi, a, k.b, k.c, 2, 3);
}

Mat3 Gamma2ApplyDerivative(const Vec3& phi, const Vec3& a) {
  // Gamma2(phi) a = a / 2 + c(t) phi x a + d(t) phi x (phi x a).
  const Coefficients k = CoefficientsOf(phi.norm());
  return ApplyDerivative(phi, a, k.c, k.d, 3, 4);
}

Mat3 Hat(const Vec3& w) {
  Mat3 W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return W;
}

Vec3 Vee(const Mat3& W) {
  return 0.5 * Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}

Mat3 Exp(const Vec3& phi, Mat3* d_R_d_phi) {
  const Coefficients k = CoefficientsOf(phi.norm());
  const Mat3 Phi = Hat(phi);
  const Mat3 Phi2 = Phi * Phi;
  if (d_R_d_phi) *d_R_d_phi = Mat3::Identity() - k.b * Phi + k.c * Phi2;
  return Mat3::Identity() + k.a * Phi + k.b * Phi2;
}

Vec3 Log(const Mat3& R, Mat3* d_phi_d_R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double n = v.norm();
  Vec3 phi;
  if (n < 1e-8) {
    // angle = 2 atan2(n, w) ~= 2 n / w (1 - n^2 / (3 w^2)).
    phi = (2.0 / q.w()) * (1.0 - n * n / (3.0 * q.w() * q.w())) * v;
  } else {
    phi = (2.0 * std::atan2(n, q.w()) / n) * v;
  }
  if (d_phi_d_R) *d_phi_d_R = RightJacobianInverse(phi);
  return phi;
}

Mat3 RightJacobian(const Vec3& phi) {
  const Coefficients k = CoefficientsOf(phi.norm());
  const Mat3 Phi = Hat(phi);
  return Mat3::Identity() - k.b * Phi + k.c * Phi * Phi;
}

Mat3 RightJacobianInverse(const Vec3& phi) {
  const double t = phi.norm();
  const Mat3 Phi = Hat(phi);
  double e;  // (1 - (t/2) cot(t/2)) / t^2
  if (t < kSmallAngleInverse) {
    const double t2 = t * t;
    e = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double h = 0.5 * t;
    e = (1.0 - h * std::cos(h) / std::sin(h)) / (t * t);
  }
  return Mat3::Identity() + 0.5 * Phi + e * Phi * Phi;
}

Mat3 LeftJacobian(const Vec3& phi) { return RightJacobian(-phi); }

Mat3 LeftJacobianInverse(const Vec3& phi) { return RightJacobianInverse(-phi); }

Mat3 Gamma2(const Vec3& phi) {
  const Coefficients k = CoefficientsOf(phi.norm());
  const Mat3 Phi = Hat(phi);
  return 0.5 * Mat3::Identity() + k.c * Phi + k.d * Phi * Phi;
}

Mat3 NearestRotation(const Mat3& M) {
  Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Pose ExpSE3(const Eigen::Matrix<double, 6, 1>& xi) {
  const Vec3 rho = xi.head<3>(), phi = xi.tail<3>();
  return {Exp(phi), LeftJacobian(phi) * rho};
}

Eigen::Matrix<double, 6, 1> LogSE3(const Pose& g) {
  Eigen::Matrix<double, 6, 1> xi;
  const Vec3 phi = Log(g.R);
  xi.head<3>() = LeftJacobianInverse(phi) * g.T;
  xi.tail<3>() = phi;
  return xi;
}

double RotationAngle(const Mat3& R) { return Log(R).norm(); }

}  // namespace viomc::core
