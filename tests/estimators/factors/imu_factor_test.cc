/// The IMU factor: ceres::GradientChecker on its analytic Jacobians.
#include "estimators/factors/imu_factor.h"

#include <gtest/gtest.h>

#include "core/random.h"
#include "core/so3.h"
#include "estimators/factors/imu_preintegration.h"
#include "estimators/factors/pose_manifold.h"
#include "tests/estimators/factors/factor_testing.h"
#include "tests/testing/random_values.h"

namespace viomc::estimators::factors {
namespace {

using core::Vec3;
using testing::RandomVec3;

ImuPreintegration RandomPreintegration(core::RandomStream* rng, int ticks,
                                       const core::ImuNoiseDensities& noise, bool with_bias_walk) {
  ImuPreintegration p(RandomVec3(rng, 0.01), RandomVec3(rng, 0.1), noise, with_bias_walk);
  const Vec3 w = RandomVec3(rng, 1.0), a = Vec3(0, 0, 9.81) + RandomVec3(rng, 2.0);
  for (int k = 0; k < ticks; ++k) {
    p.Integrate({w + RandomVec3(rng, 0.3), a + RandomVec3(rng, 0.5), 0.0025});
  }
  return p;
}

TEST(ImuFactor, PassesTheGradientChecker) {
  core::RandomStream rng(6);
  PoseManifold pose_manifold;
  // Noise densities large enough that the whitened residual is O(1) for O(0.01) errors.
  core::ImuNoiseDensities noise;
  noise.gyroscope_noise_density = 1e-2;
  noise.accelerometer_noise_density = 1e-1;
  noise.gyroscope_random_walk = 1e-3;
  noise.accelerometer_random_walk = 1e-2;
  const Vec3 gravity_s(0, 0, -9.81);
  // Odd trials whiten with the bias walk inside the interval (a full 15x15 S).
  for (int trial = 0; trial < 6; ++trial) {
    const ImuPreintegration p = RandomPreintegration(&rng, 16 + 8 * trial, noise, trial % 2);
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

}  // namespace
}  // namespace viomc::estimators::factors
