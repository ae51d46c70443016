/// The world-point pixel residual: ceres::GradientChecker, and the same residual as the anchored
/// inverse-depth factor for the same point.
#include "estimators/factors/point_reprojection_factor.h"

#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/random.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/reprojection_factor.h"
#include "estimators/triangulation.h"
#include "tests/estimators/factors/factor_testing.h"

namespace viomc::estimators::factors {
namespace {

using core::Vec3;
using testing::RandomVec3;

core::Pose Extrinsics(core::RandomStream* rng) {
  core::Pose g_bc;
  g_bc.R = core::Exp(Vec3(-M_PI / 2, 0, 0)) * core::Exp(RandomVec3(rng, 0.05));
  g_bc.T = RandomVec3(rng, 0.05);
  return g_bc;
}

TEST(PointReprojectionFactor, PassesTheGradientChecker) {
  core::RandomStream rng(11);
  PoseManifold manifold;
  const core::PinholeCamera camera;
  const core::Pose g_bc = Extrinsics(&rng);
  int checked = 0;
  for (int trial = 0; trial < 50 && checked < 10; ++trial) {
    const auto pose = RandomPose(&rng);
    // A point 2-8 m in front of the camera, near its optical axis.
    const core::Pose g_sc = GetPose(pose.data()) * g_bc;
    const Vec3 X_c(0.5 * rng.Normal(), 0.5 * rng.Normal(), rng.Uniform(2.0, 8.0));
    Vec3 X_s = g_sc * X_c;
    const PointReprojectionFactor factor(
        core::Vec2(320 + 50 * rng.Normal(), 240 + 50 * rng.Normal()), 0.7, &camera, g_bc);
    EXPECT_TRUE(GradientsAgree(factor, {&manifold, nullptr}, {pose.data(), X_s.data()}, 1e-6))
        << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 10);
}

TEST(PointReprojectionFactor, EqualsTheAnchoredResidualOfTheSamePoint) {
  core::RandomStream rng(12);
  const core::PinholeCamera camera;
  const core::Pose g_bc = Extrinsics(&rng);
  double pose_a[7], pose_i[7];
  SetPose(core::Exp(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3), pose_a);
  SetPose(core::Exp(Vec3(0.15, 0.1, 0.35)), Vec3(1.3, 2.1, 2.9), pose_i);
  const Vec3 inverse_depth(0.1, -0.05, 0.2);
  const Vec3 X_s = InverseDepthToPoint(inverse_depth, GetPose(pose_a) * g_bc);
  const core::Vec2 uv(310.0, 250.0);
  const ReprojectionFactor anchored(uv, 0.7, &camera, g_bc);
  const PointReprojectionFactor point(uv, 0.7, &camera, g_bc);
  double r_anchored[2], r_point[2];
  const double* a[3] = {pose_a, pose_i, inverse_depth.data()};
  const double* p[2] = {pose_i, X_s.data()};
  ASSERT_TRUE(anchored.Evaluate(a, r_anchored, nullptr));
  ASSERT_TRUE(point.Evaluate(p, r_point, nullptr));
  // Both are pi(.) of the same camera point, computed along two paths: rounding only.
  EXPECT_NEAR(r_point[0], r_anchored[0], 1e-9);
  EXPECT_NEAR(r_point[1], r_anchored[1], 1e-9);
}

TEST(PointReprojectionFactor, BehindTheCameraIsNotEvaluated) {
  const core::PinholeCamera camera;
  const core::Pose g_bc;  // camera = body: looks along +z
  double pose[7];
  SetPose(core::Mat3::Identity(), Vec3::Zero(), pose);
  const Vec3 X_s(0.0, 0.0, -1.0);
  const PointReprojectionFactor factor(core::Vec2(320, 240), 1.0, &camera, g_bc);
  double r[2];
  const double* p[2] = {pose, X_s.data()};
  EXPECT_FALSE(factor.Evaluate(p, r, nullptr));
}

}  // namespace
}  // namespace viomc::estimators::factors
