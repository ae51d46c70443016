#include "simulation/trajectory.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/imu_integration.h"
#include "core/time.h"
#include "tests/testing/rk4.h"

namespace viomc::simulation {
namespace {

std::vector<TrajectorySample> Simulate(uint64_t seed, double duration_s = 80.0) {
  TrajectoryOptions options;
  options.duration_s = duration_s;
  core::RandomStream rng(seed, "trajectory");
  return SimulateTrajectory(options, &rng);
}

TEST(Trajectory, HasOneSampleEveryTickAndStartsAtRest) {
  const auto t = Simulate(0);
  ASSERT_EQ(t.size(), 32001u);  // ticks 0..32000
  EXPECT_EQ(t.back().t_ns, 80 * core::kNsPerSecond);
  EXPECT_EQ(t[0].T_sb, Vec3::Zero());
  EXPECT_EQ(t[0].V_sb, Vec3::Zero());
  EXPECT_EQ(t[0].R_sb, Mat3::Identity());
}

TEST(Trajectory, VelocityAndAngleStayWithinBoundsUpToOneTick) {
  // The flip acts on the tick after a bound is crossed, so a component can exceed its bound by at
  // most one tick of its input: |alpha_i| dt for V, |omega_i| dt for theta.
  const TrajectoryOptions options;
  const double dt = core::ToSeconds(core::kImuPeriodNs);
  for (uint64_t seed : {0, 1, 2}) {
    const auto t = Simulate(seed);
    double alpha_max = 0.0;
    for (const auto& s : t) alpha_max = std::max(alpha_max, s.alpha_s.cwiseAbs().maxCoeff());
    Vec3 theta = Vec3::Zero();
    for (size_t k = 0; k < t.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(t[k].V_sb[i], options.velocity_max[i] + alpha_max * dt) << k;
        ASSERT_GE(t[k].V_sb[i], options.velocity_min[i] - alpha_max * dt) << k;
        ASSERT_LE(std::abs(theta[i]), options.angle_bound + 2.0 * t[k].omega_s.norm() * dt + 1e-12);
      }
      theta += t[k].omega_s * dt;
    }
  }
}

TEST(Trajectory, PositionStaysInsideItsBounds) {
  // The guard starts braking at brake_accel when the stopping distance reaches a wall, so the
  // path stops at the wall up to one tick of travel, |V| dt <= 3.1 m/s * 2.5 ms < 1 cm.
  const TrajectoryOptions options;
  for (uint64_t seed : {0, 1, 2, 3, 4}) {
    for (const auto& s : Simulate(seed)) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(s.T_sb[i], options.position_max[i] + 0.01) << seed;
        ASSERT_GE(s.T_sb[i], options.position_min[i] - 0.01) << seed;
      }
    }
  }
}

TEST(Trajectory, WithoutTheGuardTheFlipRuleAloneOvershoots) {
  // The flip rule acts on the acceleration only: with a near-zero inward acceleration the path
  // runs on past a wall (world seed 0 reaches x = -11.9 m against -6 m).
  TrajectoryOptions options;
  options.brake_accel = 0.0;
  core::RandomStream rng(0, "trajectory");
  double x_min = 0.0;
  for (const auto& s : SimulateTrajectory(options, &rng)) x_min = std::min(x_min, s.T_sb.x());
  EXPECT_LT(x_min, options.position_min.x() - 1.0);
}

TEST(Trajectory, PathLengthIsInThePapersRange) {
  // The paper reports 127.76 m over 80 s (the original brief expected ~130-140 m); world seeds 0-7
  // give 136-147 m. Accept +-20 % of the paper's figure.
  for (uint64_t seed : {0, 1, 2, 3}) {
    const double length = PathLength(Simulate(seed));
    EXPECT_GT(length, 0.8 * 127.76) << seed;
    EXPECT_LT(length, 1.2 * 127.76) << seed;
  }
}

TEST(Trajectory, RotationFollowsTheSpatialAngularVelocity) {
  // R_k+1 = Exp(omega_s dt) R_k (docs/design.md section 3), to rounding.
  const auto t = Simulate(5, 5.0);
  const double dt = core::ToSeconds(core::kImuPeriodNs);
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    ASSERT_LT((t[k + 1].R_sb - core::Exp(t[k].omega_s * dt) * t[k].R_sb).norm(), 1e-13);
  }
}

TEST(Trajectory, NoiseFreeImuIntegratesToTheGroundTruth) {
  // Integrate the true IMU of the whole 80 s from the true initial state with an independent RK4
  // (2 substeps per tick) and compare with the ground truth at every tick.
  // Bound: RK4's local error is ~ (|w| h)^5 and rounding ~1e-16 per tick; an attitude error d
  // becomes a velocity error ~ d |a| t, so over 32000 ticks the two integrations must agree to far
  // better than 1e-6 m (seen: 2e-10 m). A model inconsistency is far above it: integrating the
  // spatial alpha_s as constant over each tick instead of the body-frame IMU errs by 1e-4 m after
  // 1 s and 1.8 m over the 80 s of the default world.
  const auto t = Simulate(0);
  const testing::Rk4Deviation d = testing::MaxRk4Deviation(
      t, core::ToSeconds(core::kImuPeriodNs), TrajectoryOptions().gravity_s, 2);
  const double max_pos = d.position, max_vel = d.velocity, max_rot = d.rotation;
  EXPECT_LT(max_pos, 1e-6);
  EXPECT_LT(max_vel, 1e-7);
  EXPECT_LT(max_rot, 1e-9);
  std::printf("max errors over 80 s: position %.3g m, velocity %.3g m/s, rotation %.3g rad\n",
              max_pos, max_vel, max_rot);
}

TEST(Trajectory, TrueImuIsTheBodyFrameInput) {
  const auto t = Simulate(3, 2.0);
  const Vec3 g = TrajectoryOptions().gravity_s;
  for (const auto& s : t) {
    EXPECT_LT((s.R_sb * s.gyro_b - s.omega_s).norm(), 1e-15);
    EXPECT_LT((s.R_sb * s.accel_b + g - s.alpha_s).norm(), 1e-12);
  }
}

TEST(Trajectory, SameSeedSameTrajectoryOtherSeedOtherTrajectory) {
  const auto a = Simulate(9, 3.0), b = Simulate(9, 3.0), c = Simulate(10, 3.0);
  for (size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].T_sb, b[k].T_sb);
  EXPECT_NE(a.back().T_sb, c.back().T_sb);
}

TEST(Trajectory, OptionsAreValidated) {
  TrajectoryOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.duration_s = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("duration", 0), 0u);
  o.duration_s = 1.0001;
  EXPECT_FALSE(o.IsValid(&why));
  o.duration_s = 1.0;
  o.sigma_alpha = -0.1;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace viomc::simulation
