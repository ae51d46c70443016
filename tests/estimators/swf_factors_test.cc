/// The smoother's building blocks: the pose manifold's invariants and ceres::GradientChecker on
/// every cost function (IMU, reprojection, anchor reprojection, linear prior).
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/random.h"
#include "core/so3.h"
#include "estimators/swf/imu_factor.h"
#include "estimators/swf/imu_preintegration.h"
#include "estimators/swf/marginalization.h"
#include "estimators/swf/pose_manifold.h"
#include "estimators/swf/reprojection_factor.h"
#include "tests/testing/numeric_jacobian.h"
#include "tests/testing/random_values.h"

namespace viomc::estimators::swf {
namespace {

using core::Mat3;
using core::Vec3;
using testing::MatricesNear;
using testing::NumericJacobian;
using testing::RandomVec3;

std::array<double, 7> RandomPose(core::RandomStream* rng) {
  std::array<double, 7> x;
  SetPose(core::Exp(RandomVec3(rng, 1.5)), RandomVec3(rng, 2.0), x.data());
  return x;
}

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

/// Probes a cost function; manifolds has one entry per parameter block (nullptr: Euclidean).
::testing::AssertionResult GradientsAgree(const ceres::CostFunction& cost,
                                          const std::vector<const ceres::Manifold*>& manifolds,
                                          const std::vector<const double*>& parameters,
                                          double relative_precision) {
  // GradientChecker differentiates by Ridders' method; its default first step (32 x 1e-2 of each
  // parameter) can move a point behind a camera, where the pixel residuals are undefined.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-4;
  ceres::GradientChecker checker(&cost, &manifolds, numeric);
  // ProbeResults holds Eigen matrices that Ceres allocates with plain malloc, while this build's
  // Eigen (AVX, or AddressSanitizer) frees with its own aligned free: destroying them here would
  // free them the wrong way (CMakeLists.txt). So the probe keeps its results inside Ceres, and
  // only when it fails does a second probe fill a ProbeResults for the log, which is then
  // deliberately never destroyed.
  if (checker.Probe(parameters.data(), relative_precision, nullptr)) {
    return ::testing::AssertionSuccess();
  }
  auto* results = new ceres::GradientChecker::ProbeResults;  // not deleted, see above
  checker.Probe(parameters.data(), relative_precision, results);
  return ::testing::AssertionFailure() << results->error_log;
}

ImuPreintegration RandomPreintegration(core::RandomStream* rng, int ticks,
                                       const core::ImuNoiseDensities& noise) {
  ImuPreintegration p(RandomVec3(rng, 0.01), RandomVec3(rng, 0.1), noise);
  const Vec3 w = RandomVec3(rng, 1.0), a = Vec3(0, 0, 9.81) + RandomVec3(rng, 2.0);
  for (int k = 0; k < ticks; ++k) {
    p.Integrate({w + RandomVec3(rng, 0.3), a + RandomVec3(rng, 0.5), 0.0025});
  }
  return p;
}

TEST(SwfFactors, ImuFactorPassesTheGradientChecker) {
  core::RandomStream rng(6);
  PoseManifold pose_manifold;
  // Noise densities large enough that the whitened residual is O(1) for O(0.01) errors.
  core::ImuNoiseDensities noise;
  noise.gyroscope_noise_density = 1e-2;
  noise.accelerometer_noise_density = 1e-1;
  noise.gyroscope_random_walk = 1e-3;
  noise.accelerometer_random_walk = 1e-2;
  const Vec3 gravity_s(0, 0, -9.81);
  for (int trial = 0; trial < 5; ++trial) {
    const ImuPreintegration p = RandomPreintegration(&rng, 16 + 8 * trial, noise);
    const ImuFactor factor(p, gravity_s);
    core::NavState x_i;
    x_i.R_sb = core::Exp(RandomVec3(&rng, 1.0));
    x_i.T_sb = RandomVec3(&rng, 2.0);
    x_i.V_sb = RandomVec3(&rng, 1.0);
    x_i.b_g = p.b_g0() + RandomVec3(&rng, 0.005);
    x_i.b_a = p.b_a0() + RandomVec3(&rng, 0.05);
    core::NavState x_j = p.Predict(x_i, gravity_s);
    x_j.R_sb = x_j.R_sb * core::Exp(RandomVec3(&rng, 0.02));
    x_j.T_sb += RandomVec3(&rng, 0.02);
    x_j.V_sb += RandomVec3(&rng, 0.02);
    x_j.b_g = x_i.b_g + RandomVec3(&rng, 0.001);
    x_j.b_a = x_i.b_a + RandomVec3(&rng, 0.01);
    double pose_i[7], motion_i[9], pose_j[7], motion_j[9];
    SetPose(x_i.R_sb, x_i.T_sb, pose_i);
    SetPose(x_j.R_sb, x_j.T_sb, pose_j);
    Eigen::Map<Eigen::Matrix<double, 9, 1>> m_i(motion_i), m_j(motion_j);
    m_i << x_i.V_sb, x_i.b_g, x_i.b_a;
    m_j << x_j.V_sb, x_j.b_g, x_j.b_a;
    // GradientChecker compares entry by entry relatively. Ridders' estimates of this factor's
    // Jacobian (entries up to ~1.5e3) carry absolute errors up to ~1e-10, so its smallest
    // nonzero entries (~1e-6, bias columns) can differ by ~1e-4 relatively (1.7e-5 was seen
    // under another rounding); a wrong block is off by O(1).
    EXPECT_TRUE(GradientsAgree(factor, {&pose_manifold, nullptr, &pose_manifold, nullptr},
                               {pose_i, motion_i, pose_j, motion_j}, 1e-4))
        << "trial " << trial;
  }
}

TEST(SwfFactors, ReprojectionFactorsPassTheGradientChecker) {
  core::RandomStream rng(7);
  PoseManifold pose_manifold;
  const core::PinholeCamera camera;
  core::Pose g_bc;
  g_bc.R = core::Exp(Vec3(-M_PI / 2, 0, 0)) * core::Exp(RandomVec3(&rng, 0.05));
  g_bc.T = RandomVec3(&rng, 0.05);
  int checked = 0;
  for (int trial = 0; trial < 50 && checked < 10; ++trial) {
    const auto pose_a = RandomPose(&rng);
    // The second pose near the first, so that the point is in front of both cameras.
    double pose_i[7];
    Eigen::Matrix<double, 6, 1> d;
    d << RandomVec3(&rng, 0.1), RandomVec3(&rng, 0.3);
    pose_manifold.Plus(pose_a.data(), d.data(), pose_i);
    double landmark[3] = {0.3 * rng.Normal(), 0.3 * rng.Normal(), rng.Uniform(0.05, 0.5)};
    const ReprojectionFactor factor(core::Vec2(320 + 50 * rng.Normal(), 240 + 50 * rng.Normal()),
                                    0.7, &camera, g_bc);
    double r[2];
    const double* params[3] = {pose_a.data(), pose_i, landmark};
    if (!factor.Evaluate(params, r, nullptr)) continue;  // behind camera i
    EXPECT_TRUE(GradientsAgree(factor, {&pose_manifold, &pose_manifold, nullptr},
                               {pose_a.data(), pose_i, landmark}, 1e-6))
        << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 10);
  const AnchorReprojectionFactor anchor(core::Vec2(300, 200), 1.3, &camera);
  double landmark[3] = {0.1, -0.2, 0.3};
  EXPECT_TRUE(GradientsAgree(anchor, {nullptr}, {landmark}, 1e-6));
}

TEST(SwfFactors, ReprojectionMatchesTheWorldPointProjection) {
  // The scaled form of the factor equals projecting X_s = g_sa (alpha, beta, 1) / rho.
  core::RandomStream rng(8);
  const core::PinholeCamera camera;
  core::Pose g_bc;
  g_bc.R = core::Exp(Vec3(-M_PI / 2, 0, 0));
  g_bc.T = Vec3(0.02, -0.01, 0.03);
  double pose_a[7], pose_i[7];
  SetPose(core::Exp(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3), pose_a);
  SetPose(core::Exp(Vec3(0.15, 0.1, 0.35)), Vec3(1.3, 2.1, 2.9), pose_i);
  double landmark[3] = {0.1, -0.05, 0.2};
  const core::Pose g_sca = GetPose(pose_a) * g_bc, g_sci = GetPose(pose_i) * g_bc;
  const Vec3 X_s = g_sca * (Vec3(landmark[0], landmark[1], 1.0) / landmark[2]);
  const core::Vec2 uv = camera.Project(g_sci.Inverse() * X_s);
  const ReprojectionFactor factor(uv, 1.0, &camera, g_bc);
  const double* params[3] = {pose_a, pose_i, landmark};
  double r[2];
  ASSERT_TRUE(factor.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 0.0, 1e-9);
  EXPECT_NEAR(r[1], 0.0, 1e-9);
}

TEST(SwfFactors, PriorFactorPassesTheGradientChecker) {
  core::RandomStream rng(9);
  PoseManifold pose_manifold;
  auto pose0 = RandomPose(&rng), pose1 = RandomPose(&rng);
  double motion[9];
  for (double& v : motion) v = rng.Normal();
  const std::vector<Variable> vars = {
      {pose0.data(), 7, true}, {motion, 9, false}, {pose1.data(), 7, true}};
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(21, 21);
  const Eigen::VectorXd r0 = Eigen::VectorXd::Random(21);
  const PriorFactor prior(vars, J, r0);
  // Away from the linearization point, where Jr^-1 matters.
  double d[6] = {0.3, -0.2, 0.1, 0.5, 0.5, -0.5}, moved0[7], moved1[7];
  pose_manifold.Plus(pose0.data(), d, moved0);
  pose_manifold.Plus(pose1.data(), d, moved1);
  double moved_motion[9];
  for (int i = 0; i < 9; ++i) moved_motion[i] = motion[i] + 0.1 * i;
  EXPECT_TRUE(GradientsAgree(prior, {&pose_manifold, nullptr, &pose_manifold},
                             {moved0, moved_motion, moved1}, 1e-6));
  // At the linearization point the residual is r0.
  Eigen::VectorXd r(21);
  const double* at_x0[3] = {pose0.data(), motion, pose1.data()};
  ASSERT_TRUE(prior.Evaluate(at_x0, r.data(), nullptr));
  EXPECT_TRUE(MatricesNear(r, r0, 1e-14));
}

}  // namespace
}  // namespace viomc::estimators::swf
