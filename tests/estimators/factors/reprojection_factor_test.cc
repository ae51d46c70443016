/// The reprojection factors: ceres::GradientChecker on both, and the scaled residual against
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

TEST(ReprojectionFactor, BothFactorsPassTheGradientChecker) {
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

TEST(ReprojectionFactor, MatchesTheWorldPointProjection) {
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

}  // namespace
}  // namespace viomc::estimators::factors
