/// The reprojection factors: ceres::GradientChecker on all three, and the scaled residual against
/// projecting the world point.
#include "estimators/factors/reprojection_factor.h"

#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/random.h"
#include "core/so3.h"
#include "estimators/factors/pose_manifold.h"
#include "tests/estimators/factors/factor_testing.h"
#include "tests/testing/random_values.h"

namespace viomc::estimators::factors {
namespace {

using core::Vec3;
using testing::RandomVec3;

TEST(ReprojectionFactor, EveryFactorPassesTheGradientChecker) {
  // The fixed-anchor factor is ReprojectionFactor with pose_a held at a copy: its residual must
  // equal that factor's at the same blocks (the same code, so bit-equal), and its Jacobians, over
  // (pose_i, landmark), pass the checker at the same random poses.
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
    const core::Vec2 uv(320 + 50 * rng.Normal(), 240 + 50 * rng.Normal());
    const ReprojectionFactor factor(uv, 0.7, &camera, g_bc);
    double r[2];
    const double* params[3] = {pose_a.data(), pose_i, landmark};
    if (!factor.Evaluate(params, r, nullptr)) continue;  // behind camera i
    EXPECT_TRUE(GradientsAgree(factor, {&pose_manifold, &pose_manifold, nullptr},
                               {pose_a.data(), pose_i, landmark}, 1e-6))
        << "trial " << trial;
    const FixedAnchorReprojectionFactor fixed(uv, 0.7, &camera, g_bc, pose_a.data());
    double r_fixed[2];
    const double* fixed_params[2] = {pose_i, landmark};
    ASSERT_TRUE(fixed.Evaluate(fixed_params, r_fixed, nullptr));
    EXPECT_EQ(r[0], r_fixed[0]);
    EXPECT_EQ(r[1], r_fixed[1]);
    EXPECT_TRUE(GradientsAgree(fixed, {&pose_manifold, nullptr}, {pose_i, landmark}, 1e-6))
        << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 10);
  const AnchorReprojectionFactor anchor(core::Vec2(300, 200), 1.3, &camera);
  double landmark[3] = {0.1, -0.2, 0.3};
  EXPECT_TRUE(GradientsAgree(anchor, {nullptr}, {landmark}, 1e-6));
}

/// Two nearby views of one landmark (pose blocks, extrinsics) and its exact projection in view i.
struct TwoViews {
  core::Pose g_bc{core::Exp(Vec3(-M_PI / 2, 0, 0)), Vec3(0.02, -0.01, 0.03)};
  double pose_a[7], pose_i[7];
  double landmark[3] = {0.1, -0.05, 0.2};

  TwoViews() {
    SetPose(core::Exp(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3), pose_a);
    SetPose(core::Exp(Vec3(0.15, 0.1, 0.35)), Vec3(1.3, 2.1, 2.9), pose_i);
  }
  /// pi of X_s = g_sa (alpha, beta, 1) / rho seen from camera i.
  core::Vec2 Projected(const core::PinholeCamera& camera) const {
    const core::Pose g_sca = GetPose(pose_a) * g_bc, g_sci = GetPose(pose_i) * g_bc;
    const Vec3 X_s = g_sca * (Vec3(landmark[0], landmark[1], 1.0) / landmark[2]);
    return camera.Project(g_sci.Inverse() * X_s);
  }
};

TEST(ReprojectionFactor, MatchesTheWorldPointProjection) {
  // The scaled form of the factor equals projecting X_s = g_sa (alpha, beta, 1) / rho.
  const core::PinholeCamera camera;
  const TwoViews v;
  const ReprojectionFactor factor(v.Projected(camera), 1.0, &camera, v.g_bc);
  const double* params[3] = {v.pose_a, v.pose_i, v.landmark};
  double r[2];
  ASSERT_TRUE(factor.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 0.0, 1e-9);
  EXPECT_NEAR(r[1], 0.0, 1e-9);
}

TEST(ReprojectionFactor, ResidualIsThePixelErrorOverSigma) {
  // A sighting off by a known pixel offset delta from the exact projection, at sigma != 1:
  // r = (pi(h) - uv) / sigma = -delta / sigma (the header's convention: predicted minus
  // measured). With the pose and landmark as in MatchesTheWorldPointProjection (residual 1e-9
  // there at zero offset), the only error is rounding, far below the 1e-9 px used.
  // Rules out weighting by 1/sigma^2 (information instead of square-root information) or by
  // 1/sqrt(sigma): both agree with 1/sigma only at sigma = 1, where every other test runs; the
  // two sigmas 0.4 and 2.5 differ from 1 by a factor >= 1.58 in either direction.
  const core::PinholeCamera camera;
  const TwoViews v;
  const core::Vec2 predicted = v.Projected(camera);
  const core::Vec2 delta(3.0, -2.0);
  const core::Vec2 anchor_predicted(camera.fx * v.landmark[0] + camera.cx,
                                    camera.fy * v.landmark[1] + camera.cy);
  for (double sigma : {0.4, 2.5}) {
    const ReprojectionFactor factor(predicted + delta, sigma, &camera, v.g_bc);
    const double* params[3] = {v.pose_a, v.pose_i, v.landmark};
    double r[2];
    ASSERT_TRUE(factor.Evaluate(params, r, nullptr));
    EXPECT_NEAR(r[0], -delta.x() / sigma, 1e-9) << "sigma " << sigma;
    EXPECT_NEAR(r[1], -delta.y() / sigma, 1e-9) << "sigma " << sigma;
    const AnchorReprojectionFactor anchor(anchor_predicted + delta, sigma, &camera);
    const double* anchor_params[1] = {v.landmark};
    ASSERT_TRUE(anchor.Evaluate(anchor_params, r, nullptr));
    EXPECT_NEAR(r[0], -delta.x() / sigma, 1e-12) << "sigma " << sigma;
    EXPECT_NEAR(r[1], -delta.y() / sigma, 1e-12) << "sigma " << sigma;
  }
}

}  // namespace
}  // namespace viomc::estimators::factors
