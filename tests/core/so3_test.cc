#include "core/so3.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <vector>

#include "core/random.h"
#include "tests/testing/numeric_jacobian.h"

namespace viomc::core {
namespace {

using testing::MatricesNear;
using testing::NumericJacobian;

Vec3 RandomUnit(RandomStream* rng) {
  Vec3 v(rng->Normal(), rng->Normal(), rng->Normal());
  return v.normalized();
}

/// Rotation vectors of many sizes: tiny, around the series threshold, generic, and near pi.
std::vector<Vec3> TestVectors() {
  RandomStream rng(7);
  std::vector<Vec3> out;
  for (double angle : {0.0, 1e-12, 1e-8, 1e-5, 0.00999999, 0.01, 0.0100001, 0.2499999, 0.25,
                       0.2500001, 1.0, 2.0, 3.0, M_PI - 1e-3, M_PI - 1e-7}) {
    for (int i = 0; i < 4; ++i) out.push_back(angle * RandomUnit(&rng));
  }
  return out;
}

TEST(So3, HatIsCrossProductAndVeeInvertsIt) {
  RandomStream rng(1);
  for (int i = 0; i < 20; ++i) {
    const Vec3 w(rng.Normal(), rng.Normal(), rng.Normal());
    const Vec3 v(rng.Normal(), rng.Normal(), rng.Normal());
    EXPECT_LT((Hat(w) * v - w.cross(v)).norm(), 1e-15 * (1 + w.norm() * v.norm()));
    EXPECT_EQ(Vee(Hat(w)), w);
    EXPECT_TRUE(Hat(w).isApprox(-Hat(w).transpose()));
  }
}

TEST(So3, ExpIsARotationMatchingAngleAxis) {
  for (const Vec3& phi : TestVectors()) {
    const Mat3 R = Exp(phi);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    const Mat3 reference = phi.norm() > 0
                               ? Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix()
                               : Mat3::Identity();
    EXPECT_LT((R - reference).norm(), 1e-14) << phi.transpose();
  }
}

TEST(So3, LogInvertsExpBelowPi) {
  for (const Vec3& phi : TestVectors()) {
    // Near pi, Log(Exp(phi)) is phi up to the conditioning of the angle, ~eps / (pi - |phi|).
    const double tol = 1e-13 + 4e-16 / std::max(1e-16, M_PI - phi.norm());
    EXPECT_LT((Log(Exp(phi)) - phi).norm(), tol) << phi.transpose();
  }
}

TEST(So3, ExpInvertsLogIncludingHalfTurns) {
  RandomStream rng(2);
  for (int i = 0; i < 50; ++i) {
    const Vec3 n = RandomUnit(&rng);
    // An exact half turn, and random rotations.
    const Mat3 half_turn = 2.0 * n * n.transpose() - Mat3::Identity();
    const Mat3 random = Eigen::Quaterniond(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal())
                            .normalized()
                            .toRotationMatrix();
    for (const Mat3& R : {half_turn, random}) {
      const Vec3 phi = Log(R);
      EXPECT_LE(phi.norm(), M_PI + 1e-12);
      EXPECT_LT((Exp(phi) - R).norm(), 1e-13);
    }
    EXPECT_NEAR(Log(half_turn).norm(), M_PI, 1e-12);
  }
}

TEST(So3, RightJacobianMatchesNumericDerivativeOfExp) {
  for (const Vec3& phi : TestVectors()) {
    // Jr(phi) = d/dd Log(Exp(phi)^T Exp(phi + d)) at d = 0.
    const Mat3 R0 = Exp(phi);
    auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return Log(R0.transpose() * Exp(phi + Vec3(d)));
    };
    Mat3 d_R_d_phi;
    Exp(phi, &d_R_d_phi);
    const Eigen::MatrixXd numeric = NumericJacobian(f, Eigen::VectorXd::Zero(3));
    EXPECT_TRUE(MatricesNear(RightJacobian(phi), numeric, 1e-8)) << phi.transpose();
    EXPECT_TRUE(MatricesNear(d_R_d_phi, numeric, 1e-8));
  }
}

TEST(So3, LogDerivativeIsInverseRightJacobian) {
  for (const Vec3& phi : TestVectors()) {
    if (phi.norm() > 3.0) continue;  // Log jumps at pi: a central difference there is meaningless.
    const Mat3 R = Exp(phi);
    auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return Log(R * Exp(Vec3(d))); };
    Mat3 d_phi_d_R;
    Log(R, &d_phi_d_R);
    EXPECT_TRUE(MatricesNear(d_phi_d_R, NumericJacobian(f, Eigen::VectorXd::Zero(3)), 1e-7))
        << phi.transpose();
  }
}

TEST(So3, JacobianIdentities) {
  for (const Vec3& phi : TestVectors()) {
    const Mat3 I = Mat3::Identity();
    EXPECT_LT((RightJacobian(phi) * RightJacobianInverse(phi) - I).norm(), 1e-9);
    EXPECT_LT((LeftJacobian(phi) * LeftJacobianInverse(phi) - I).norm(), 1e-9);
    // Jl(phi) = Exp(phi) Jr(phi), and both fix the rotation axis.
    EXPECT_LT((LeftJacobian(phi) - Exp(phi) * RightJacobian(phi)).norm(), 1e-14);
    EXPECT_LT((RightJacobian(phi) * phi - phi).norm(), 1e-14);
  }
}

/// int_0^1 Exp(phi s) ds and int_0^1 int_0^s Exp(phi r) dr ds by composite Simpson quadrature;
/// with 2000 panels the error is ~ |phi|^4 / (180 * 2000^4) ~ 1e-14.
std::pair<Mat3, Mat3> QuadratureOfExp(const Vec3& phi) {
  const int n = 2000;
  Mat3 J = Mat3::Zero(), G = Mat3::Zero();
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    J += w * Exp(phi * s);
    G += w * (1.0 - s) * Exp(phi * s);  // int_0^1 int_0^s f(r) dr ds = int_0^1 (1 - r) f(r) dr
  }
  return {J / (3.0 * n), G / (3.0 * n)};
}

TEST(So3, LeftJacobianAndGamma2AreIntegralsOfExp) {
  for (const Vec3& phi : TestVectors()) {
    const auto [J, G] = QuadratureOfExp(phi);
    EXPECT_LT((LeftJacobian(phi) - J).norm(), 1e-12) << phi.transpose();
    EXPECT_LT((Gamma2(phi) - G).norm(), 1e-12) << phi.transpose();
  }
}

TEST(So3, SeriesAndClosedFormAgreeAtTheThreshold) {
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  // The functions move by ~|d/dphi| * 2e-16 across the gap; the two branches must agree to 1e-14.
  for (double threshold : {1e-2, 0.25}) {
    for (auto fn : {&RightJacobian, &RightJacobianInverse, &LeftJacobian, &Gamma2}) {
      const Mat3 below = fn(axis * (threshold - 1e-16));
      const Mat3 above = fn(axis * (threshold + 1e-16));
      EXPECT_LT((below - above).norm(), 1e-14) << threshold;
    }
  }
}

TEST(So3, AppliedJacobianDerivativesMatchNumeric) {
  const Vec3 a(0.3, -9.7, 2.0);
  for (const Vec3& phi : TestVectors()) {
    auto jl = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
      return LeftJacobian(Vec3(p)) * a;
    };
    auto g2 = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return Gamma2(Vec3(p)) * a; };
    EXPECT_TRUE(MatricesNear(LeftJacobianApplyDerivative(phi, a), NumericJacobian(jl, phi), 1e-8))
        << phi.transpose();
    EXPECT_TRUE(MatricesNear(Gamma2ApplyDerivative(phi, a), NumericJacobian(g2, phi), 1e-8))
        << phi.transpose();
  }
}

TEST(Se3, ExpLogRoundTripAndGroupAxioms) {
  RandomStream rng(3);
  for (int i = 0; i < 50; ++i) {
    Eigen::Matrix<double, 6, 1> xi;
    for (int k = 0; k < 6; ++k) xi(k) = rng.Normal();
    if (xi.tail<3>().norm() >= M_PI) xi.tail<3>() *= 3.0 / xi.tail<3>().norm();
    const Pose g = ExpSE3(xi);
    EXPECT_LT((LogSE3(g) - xi).norm(), 1e-12);
    const Pose e = g * g.Inverse();
    EXPECT_LT((e.R - Mat3::Identity()).norm(), 1e-14);
    EXPECT_LT(e.T.norm(), 1e-14);
    const Vec3 X(rng.Normal(), rng.Normal(), rng.Normal());
    const Pose h = ExpSE3(-0.5 * xi);
    EXPECT_LT(((g * h) * X - g * (h * X)).norm(), 1e-13);
  }
}

TEST(Se3, ExpOfPureTranslationAndPureRotation) {
  Eigen::Matrix<double, 6, 1> xi;
  xi << 1, 2, 3, 0, 0, 0;
  EXPECT_EQ(ExpSE3(xi).T, Vec3(1, 2, 3));
  xi << 0, 0, 0, 0.1, 0.2, 0.3;
  EXPECT_LT(ExpSE3(xi).T.norm(), 1e-15);
  EXPECT_LT((ExpSE3(xi).R - Exp(Vec3(0.1, 0.2, 0.3))).norm(), 1e-15);
}

TEST(So3, NearestRotationRestoresOrthonormality) {
  RandomStream rng(4);
  const Mat3 R = Exp(Vec3(0.3, -1.2, 2.0));
  Mat3 noisy = R;
  for (int i = 0; i < 9; ++i) noisy(i) += 1e-6 * rng.Normal();
  const Mat3 fixed = NearestRotation(noisy);
  EXPECT_LT((fixed.transpose() * fixed - Mat3::Identity()).norm(), 1e-14);
  EXPECT_LT((fixed - R).norm(), 1e-5);
  EXPECT_NEAR(fixed.determinant(), 1.0, 1e-14);
}

/// Long double references for small angles: the defining power series of each function, summed
/// to 30 terms (truncation ~ t^30 / 30!, nothing at t <= 1e-3), and the same series with every
/// entry replaced by its absolute value, which bounds the size of the terms a double evaluation
/// adds up (its rounding error is a few ulps of that, not of the possibly smaller result).
using Mat3L = Eigen::Matrix<long double, 3, 3>;
using Vec3L = Eigen::Matrix<long double, 3, 1>;

Mat3L HatL(const Vec3L& w) {
  Mat3L W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

/// sum_n Phi^n / (n + shift)!  (Exp: shift 0, Jl: 1, Gamma2: 2; Jr: Jl of -phi).
Mat3L SeriesL(const Mat3L& Phi, int shift) {
  Mat3L power = Mat3L::Identity(), sum = Mat3L::Zero();
  long double factorial = 1;
  for (int i = 2; i <= shift; ++i) factorial *= i;
  for (int n = 0; n < 30; ++n) {
    if (n > 0) factorial *= n + shift;
    sum += power / factorial;
    power = power * Phi;
  }
  return sum;
}

/// d/dphi of sum_n Phi^n a / (n + shift)!, column k = sum_n sum_m Phi^m E_k Phi^(n-1-m) a / .. !,
/// E_k = Hat(e_k); with abs, the same sum of entrywise absolute values.
Mat3L SeriesApplyDerivativeL(const Vec3L& phi, const Vec3L& a, int shift, bool abs) {
  const Mat3L Phi = abs ? Mat3L(HatL(phi).cwiseAbs()) : HatL(phi);
  const Vec3L av = abs ? Vec3L(a.cwiseAbs()) : a;
  Mat3L D = Mat3L::Zero();
  for (int k = 0; k < 3; ++k) {
    const Mat3L E = abs ? Mat3L(HatL(Vec3L::Unit(k)).cwiseAbs()) : HatL(Vec3L::Unit(k));
    std::vector<Mat3L> powers = {Mat3L::Identity()};
    for (int n = 1; n < 30; ++n) powers.push_back(powers.back() * Phi);
    long double factorial = 1;
    for (int i = 2; i <= shift + 1; ++i) factorial *= i;  // (1 + shift)!
    for (int n = 1; n < 30; ++n) {
      if (n > 1) factorial *= n + shift;
      Vec3L term = Vec3L::Zero();
      for (int m = 0; m < n; ++m) term += powers[m] * (E * (powers[n - 1 - m] * av));
      D.col(k) += term / factorial;
    }
  }
  return D;
}

/// Entry by entry |got - want| <= ulps * eps * magnitude.
::testing::AssertionResult WithinUlps(const Mat3& got, const Mat3L& want, const Mat3L& magnitude,
                                      double ulps) {
  const long double eps = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const long double err = std::abs(static_cast<long double>(got(i, j)) - want(i, j));
      if (err > ulps * eps * magnitude(i, j)) {
        return ::testing::AssertionFailure()
               << "entry (" << i << ", " << j << "): " << got(i, j) << " vs "
               << static_cast<double>(want(i, j)) << ", error "
               << static_cast<double>(err / (eps * magnitude(i, j))) << " ulps of the terms";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(So3, SmallAnglesMatchLongDoubleSeries) {
  // Angles 1e-8 .. 1e-3 rad, across the switches of Log (|q.vec| < 1e-8, t < 2e-8), of Jr^-1
  // (1e-2) and far below that of the coefficients (0.25). Each result must be within a few ulps
  // (8; 32 for the applied derivatives, which sum ~10 products) of the magnitude of the terms it
  // adds: e.g. an off-diagonal entry of Jr is -b Phi_ij + c (Phi^2)_ij ~ t / 2, whose t^2 part is
  // a relative t / 3 of it, so coefficient errors show at double precision even at 1e-8 rad.
  // Rules out: a closed form used at small angles (a series threshold set too low: (1 - cos t)
  // / t^2 loses ~ eps / t^2, (t^2 + 2 cos t - 2) / (2 t^4) ~ eps / t^4, the derivative
  // coefficients worse), a wrong series coefficient or sign, Log's small-angle branch without its
  // factor 2 or with the wrong half-angle (n vs 2n), and Jr^-1's series with a wrong term.
  const long double eps = std::numeric_limits<double>::epsilon();
  const Vec3 axis = Vec3(0.3, -0.5, 0.81).normalized();
  const Vec3 a(0.7, -1.2, 9.8);
  for (double t : {1e-8, 1.5e-8, 3e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3}) {
    const Vec3 phi = t * axis;
    const Vec3L phi_l = phi.cast<long double>(), a_l = a.cast<long double>();
    const Mat3L Phi = HatL(phi_l), Phi_abs = Phi.cwiseAbs();
    SCOPED_TRACE(::testing::Message() << "angle " << t);
    EXPECT_TRUE(WithinUlps(Exp(phi), SeriesL(Phi, 0), SeriesL(Phi_abs, 0), 8));
    EXPECT_TRUE(WithinUlps(LeftJacobian(phi), SeriesL(Phi, 1), SeriesL(Phi_abs, 1), 8));
    EXPECT_TRUE(WithinUlps(RightJacobian(phi), SeriesL(-Phi, 1), SeriesL(Phi_abs, 1), 8));
    EXPECT_TRUE(WithinUlps(Gamma2(phi), SeriesL(Phi, 2), SeriesL(Phi_abs, 2), 8));
    // Jr^-1 against the inverse of the long double Jr; its terms are those of I + Phi/2 + Phi^2/12.
    const Mat3L Jr_inv = SeriesL(-Phi, 1).inverse();
    EXPECT_TRUE(WithinUlps(RightJacobianInverse(phi), Jr_inv,
                           Mat3L(Mat3L::Identity() + Phi_abs / 2 + Phi_abs * Phi_abs / 12), 8));
    EXPECT_TRUE(WithinUlps(LeftJacobianApplyDerivative(phi, a),
                           SeriesApplyDerivativeL(phi_l, a_l, 1, false),
                           SeriesApplyDerivativeL(phi_l, a_l, 1, true), 32));
    EXPECT_TRUE(WithinUlps(Gamma2ApplyDerivative(phi, a),
                           SeriesApplyDerivativeL(phi_l, a_l, 2, false),
                           SeriesApplyDerivativeL(phi_l, a_l, 2, true), 32));
    // Log of the correctly rounded rotation: its off-diagonal entries carry phi to relative eps,
    // so Log must return phi to a few ulps of t.
    const Mat3 R = SeriesL(Phi, 0).cast<double>();
    const Vec3 back = Log(R);
    EXPECT_LE((back - phi).cwiseAbs().maxCoeff(), 8 * static_cast<double>(eps) * t)
        << "Log " << back.transpose() << " vs " << phi.transpose();
  }
}

}  // namespace
}  // namespace viomc::core
