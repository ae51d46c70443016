/// The pose manifold: Plus and Minus invert each other, Plus is a right perturbation, and the
/// Jacobians match numeric derivatives.
#include "estimators/factors/pose_manifold.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/random.h"
#include "core/so3.h"
#include "tests/estimators/factors/factor_testing.h"
#include "tests/testing/numeric_jacobian.h"
#include "tests/testing/random_values.h"

namespace viomc::estimators::factors {
namespace {

using core::Mat3;
using core::Vec3;
using testing::MatricesNear;
using testing::NumericJacobian;
using testing::RandomVec3;

TEST(PoseManifold, PlusOfZeroIsIdentityAndMinusInvertsPlus) {
  core::RandomStream rng(3);
  PoseManifold m;
  for (int trial = 0; trial < 20; ++trial) {
    const auto x = RandomPose(&rng);
    double zero[6] = {0, 0, 0, 0, 0, 0}, y[7], d[6];
    m.Plus(x.data(), zero, y);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(y[i], x[i], 1e-15);
    Eigen::Matrix<double, 6, 1> delta;
    delta << RandomVec3(&rng, 0.8), RandomVec3(&rng, 1.0);
    m.Plus(x.data(), delta.data(), y);
    m.Minus(y, x.data(), d);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(d[i], delta(i), 1e-12);
    // Plus(x, Minus(y, x)) = y.
    const auto z = RandomPose(&rng);
    double w[7];
    m.Minus(z.data(), x.data(), d);
    m.Plus(x.data(), d, w);
    const core::Pose g_w = GetPose(w), g_z = GetPose(z.data());
    EXPECT_LT(core::RotationAngle(g_w.R.transpose() * g_z.R), 1e-12);
    EXPECT_LT((g_w.T - g_z.T).norm(), 1e-12);
  }
}

TEST(PoseManifold, PlusIsARightPerturbation) {
  core::RandomStream rng(4);
  PoseManifold m;
  const auto x = RandomPose(&rng);
  const Vec3 d_theta = RandomVec3(&rng, 0.3);
  double delta[6] = {d_theta.x(), d_theta.y(), d_theta.z(), 0, 0, 0}, y[7];
  m.Plus(x.data(), delta, y);
  const Mat3 expected = GetPose(x.data()).R * core::Exp(d_theta);
  EXPECT_TRUE(MatricesNear(GetPose(y).R, expected, 1e-14));
}

TEST(PoseManifold, JacobiansMatchNumericDerivatives) {
  core::RandomStream rng(5);
  PoseManifold m;
  for (int trial = 0; trial < 10; ++trial) {
    const auto x = RandomPose(&rng);
    double plus[42], minus[42];
    m.PlusJacobian(x.data(), plus);
    m.MinusJacobian(x.data(), minus);
    const Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> P(plus);
    const Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> M(minus);
    auto plus_of = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      Eigen::VectorXd y(7);
      m.Plus(x.data(), d.data(), y.data());
      return y;
    };
    EXPECT_TRUE(MatricesNear(P, NumericJacobian(plus_of, Eigen::VectorXd::Zero(6)), 1e-8));
    // Minus(y, x) along y = x + h e_i in the ambient space, with y's quaternion renormalized.
    auto minus_of = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
      Eigen::VectorXd yn = y, d(6);
      yn.head<4>().normalize();
      m.Minus(yn.data(), x.data(), d.data());
      return d;
    };
    const Eigen::VectorXd x_vec = Eigen::Map<const Eigen::VectorXd>(x.data(), 7);
    // Along the tangent directions (the columns of P) the two must agree exactly.
    EXPECT_TRUE(MatricesNear(M * P, NumericJacobian(minus_of, x_vec) * P, 1e-8));
    EXPECT_TRUE(MatricesNear(M * P, Eigen::Matrix<double, 6, 6>::Identity(), 1e-14));
  }
}

}  // namespace
}  // namespace viomc::estimators::factors
