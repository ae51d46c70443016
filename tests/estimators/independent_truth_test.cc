/// The EKF on a noise-free trial against a truth integrated independently of the code they share:
/// the simulator's ground truth and the EKF's nominal state both come from
/// core::IntegrateImuStep, so an integrator bug would make them agree; here the truth is RK4 on
/// the continuous-time kinematics (tests/testing/rk4.h) driven by the world's body-frame inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "core/so3.h"
#include "core/time.h"
#include "experiments/trial_runner.h"
#include "simulation/pose_spline.h"
#include "tests/testing/rk4.h"

namespace viomc::experiments {
namespace {

TEST(IndependentTruth, NoiseFreeEkfFollowsAnRk4Truth) {
  // 20 s of the default world, a noise-free IMU (no white noise, no bias) and perfect tracks:
  // every innovation is zero to rounding, so the estimate is the exact zero-order-hold
  // integration of the true IMU. RK4 with 4 substeps per 2.5 ms tick has a local error
  // ~ (|w| h)^5 per substep, negligible, so over 8000 ticks the RK4 truth and an exact
  // integrator agree to rounding, amplified as attitude errors grow into velocity and position:
  // far below 1e-6 m, 1e-7 m/s and 1e-9 rad (the bounds of
  // Trajectory.NoiseFreeImuIntegratesToTheGroundTruth, where 80 s at 2 substeps gives 3e-10 m;
  // seen here: 2e-11 m, 2e-12 m/s, 3e-14 rad).
  // Rules out: a bug of IntegrateImuStep (or of the Exp, Jl, Gamma2 it uses) shared by the
  // simulator and the EKF, which EkfTrials.NoiseFreeInputsFollowTheTruthToMillimetres cannot see:
  // Jr in place of Jl for the velocity (the estimate leaves the RK4 truth by 0.23 m) or Jl / 2 in
  // place of Gamma2 for the position (7e-6 m), while both still match the simulator to 1e-10 m.
  simulation::WorldOptions world_options;
  world_options.trajectory.duration_s = 20.0;
  const simulation::World world = simulation::MakeWorld(world_options);
  simulation::TrialOptions trial_options;
  trial_options.imu = {0.0, 0.0, 0.0, 0.0};
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, {0, 0, 0});
  RunOptions run;
  run.start_state = StartState::kTruth;  // noise-free: the error must stay at rounding level
  const TrialRecord r = RunTrial(world, trial, "ekf", SensorsFor(world.options, trial_options, 0.1),
                                 estimators::EstimatorOptions{}, run);
  ASSERT_FALSE(r.diverged) << r.diverged_reason;
  ASSERT_GT(r.estimates.size(), 100u);

  const auto& t = world.trajectory;
  const double dt = core::ToSeconds(core::kImuPeriodNs);
  const core::Vec3 g = world.options.gravity_s();
  core::Kinematics x{t[0].R_sb, t[0].T_sb, t[0].V_sb};
  size_t tick = 0;
  double max_pos = 0, max_vel = 0, max_rot = 0;
  for (const core::NavEstimate& e : r.estimates) {
    const size_t frame_tick = static_cast<size_t>(e.x.t_ns / core::kImuPeriodNs);
    ASSERT_EQ(static_cast<int64_t>(frame_tick) * core::kImuPeriodNs, e.x.t_ns);
    ASSERT_LT(frame_tick, t.size());
    for (; tick < frame_tick; ++tick) {
      x = testing::Rk4(x, t[tick].gyro_b, t[tick].accel_b, dt, g, 4);
      x.R_sb = core::NearestRotation(x.R_sb);
    }
    max_pos = std::max(max_pos, (e.x.T_sb - x.T_sb).norm());
    max_vel = std::max(max_vel, (e.x.V_sb - x.V_sb).norm());
    max_rot = std::max(max_rot, core::Log(x.R_sb.transpose() * e.x.R_sb).norm());
  }
  std::printf(
      "noise-free EKF vs RK4 truth over %zu frames: position %.3g m, velocity %.3g m/s, "
      "rotation %.3g rad\n",
      r.estimates.size(), max_pos, max_vel, max_rot);
  EXPECT_LT(max_pos, 1e-6);
  EXPECT_LT(max_vel, 1e-7);
  EXPECT_LT(max_rot, 1e-9);
}

TEST(IndependentTruth, NoiseFreeEkfFollowsASplineWorld) {
  // A world on a pose file's trajectory (simulation/pose_spline.h): 20 s of a figure-eight given
  // at 100 Hz, the points around its bounding box. Its truth is, as in the Brownian world, the
  // exact zero-order-hold integration of its IMU, so a noise-free trial started at the truth
  // keeps every innovation at zero and the EKF on the truth to rounding: the bounds of the test
  // above. A truth that were the spline sampled at the ticks instead would leave the EKF by the
  // spline's O(dt^2) departure (PoseSpline.*FigureEight*), not rounding.
  std::vector<core::StampedPose> poses;
  for (int k = 0; k <= 2200; ++k) {
    const double t = 0.01 * k, w = 2.0 * M_PI / 10.0;
    core::StampedPose p;
    p.t_s = t;
    p.g.T = core::Vec3(3.0 * std::sin(w * t), 1.5 * std::sin(2 * w * t), 0.2 * std::sin(w * t));
    p.g.R = core::Exp(core::Vec3(0.05 * std::sin(w * t), 0.1, 0.3 * std::sin(w * t)));
    poses.push_back(p);
  }
  simulation::SplineTrajectoryOptions spline_options;
  spline_options.duration_s = 20.0;
  std::vector<simulation::TrajectorySample> samples = simulation::SampleSplineTrajectory(
      simulation::PoseSpline::Through(poses, 0.01), spline_options);
  simulation::WorldOptions world_options;
  simulation::FitPointCloudBox(samples, spline_options.cloud_margin_m, &world_options.points);
  const simulation::World world =
      simulation::MakeWorldOnTrajectory(world_options, std::move(samples));
  simulation::TrialOptions trial_options;
  trial_options.imu = {0.0, 0.0, 0.0, 0.0};
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, {0, 0, 0});
  RunOptions run;
  run.start_state = StartState::kTruth;
  const TrialRecord r = RunTrial(world, trial, "ekf", SensorsFor(world.options, trial_options, 0.1),
                                 estimators::EstimatorOptions{}, run);
  ASSERT_FALSE(r.diverged) << r.diverged_reason;
  ASSERT_GT(r.estimates.size(), 400u);
  double max_pos = 0, max_vel = 0, max_rot = 0;
  for (const core::NavEstimate& e : r.estimates) {
    const auto& s = world.trajectory.at(static_cast<size_t>(e.x.t_ns / core::kImuPeriodNs));
    max_pos = std::max(max_pos, (e.x.T_sb - s.T_sb).norm());
    max_vel = std::max(max_vel, (e.x.V_sb - s.V_sb).norm());
    max_rot = std::max(max_rot, core::Log(s.R_sb.transpose() * e.x.R_sb).norm());
  }
  std::printf("noise-free EKF on a spline world over %zu frames: position %.3g m, velocity %.3g "
              "m/s, rotation %.3g rad\n",
              r.estimates.size(), max_pos, max_vel, max_rot);
  EXPECT_LT(max_pos, 1e-6);
  EXPECT_LT(max_vel, 1e-7);
  EXPECT_LT(max_rot, 1e-9);
}

}  // namespace
}  // namespace viomc::experiments
