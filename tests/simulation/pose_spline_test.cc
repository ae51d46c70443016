#include "simulation/pose_spline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/errors.h"
#include "core/imu_integration.h"
#include "core/time.h"
#include "tests/testing/rk4.h"

namespace viomc::simulation {
namespace {

using core::StampedPose;

/// A figure-eight pose file at 100 Hz: x = a sin(w t), y = a/2 sin(2 w t), z = 0.3 sin(w t / 2),
/// the yaw turning with the direction of travel and a small roll and pitch.
std::vector<StampedPose> FigureEight(double a_m, double period_s, double duration_s) {
  const double w = 2.0 * M_PI / period_s;
  std::vector<StampedPose> poses;
  for (int k = 0; k <= static_cast<int>(duration_s * 100.0); ++k) {
    const double t = 0.01 * k;
    StampedPose p;
    p.t_s = t;
    p.g.T = Vec3(a_m * std::sin(w * t), 0.5 * a_m * std::sin(2 * w * t), 0.3 * std::sin(0.5 * w * t));
    const double yaw = std::atan2(a_m * w * std::cos(2 * w * t), a_m * w * std::cos(w * t));
    p.g.R = core::Exp(Vec3(0, 0, yaw)) * core::Exp(Vec3(0.1 * std::sin(w * t), 0.05, 0));
    poses.push_back(p);
  }
  return poses;
}

TEST(PoseSpline, DerivativesMatchNumericOnes) {
  // Central differences with h = 1e-6 s err by h^2 / 6 times the next derivative (< 1e-10 here)
  // plus rounding ~ 1e-16 |T| / h (~ 1e-9 for the velocity, 1e-9 |V| / h for A): 1e-6 bounds
  // both with margin, while a wrong basis derivative is off by O(1).
  const PoseSpline spline = PoseSpline::Through(FigureEight(3.0, 6.0, 8.0), 0.05);
  const double h = 1e-6;
  for (double t : {0.0731, 1.2345, 3.3333, 5.0101, 7.8765}) {
    const SplineState s = spline.Evaluate(t), lo = spline.Evaluate(t - h),
                      hi = spline.Evaluate(t + h);
    EXPECT_LT((s.V_sb - (hi.T_sb - lo.T_sb) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((s.A_sb - (hi.V_sb - lo.V_sb) / (2 * h)).norm(), 1e-6) << t;
    const Vec3 omega = core::Log(lo.R_sb.transpose() * hi.R_sb) / (2 * h);
    EXPECT_LT((s.omega_b - omega).norm(), 1e-6) << t;
    EXPECT_GT(s.omega_b.norm(), 0.1);  // the comparison is not of zeros
    EXPECT_GT(s.A_sb.norm(), 0.1);
  }
}

TEST(PoseSpline, IsC2AtTheKnotsAndAveragesItsControlPoints) {
  // At knot i the basis is (1/6, 4/6, 1/6) on control points i-1, i, i+1 (b1 = 5/6, b2 = 1/6,
  // b3 = 0 at u = 0), and T, V, A, R, w are continuous across it.
  std::vector<core::Pose> control(8);
  for (int i = 0; i < 8; ++i) {
    control[i].T = Vec3(i * i, std::sin(i), 0.5 * i);
    control[i].R = core::Exp(Vec3(0.1 * i, -0.05 * i * i, 0.2));
  }
  const PoseSpline spline(10.0, 0.5, control);
  EXPECT_EQ(spline.BeginS(), 10.5);
  EXPECT_EQ(spline.EndS(), 13.0);
  for (int i = 2; i <= 5; ++i) {
    const double t = 10.0 + 0.5 * i;
    const SplineState s = spline.Evaluate(t);
    EXPECT_LT((s.T_sb - (control[i - 1].T + 4 * control[i].T + control[i + 1].T) / 6).norm(),
              1e-13);
    const SplineState a = spline.Evaluate(t - 1e-9), b = spline.Evaluate(t + 1e-9);
    // Jumps across the knot would be O(1); the continuous change over 2e-9 s is ~1e-8.
    EXPECT_LT((a.T_sb - b.T_sb).norm(), 1e-7);
    EXPECT_LT((a.V_sb - b.V_sb).norm(), 1e-6);
    EXPECT_LT((a.A_sb - b.A_sb).norm(), 1e-5);
    EXPECT_LT(core::Log(a.R_sb.transpose() * b.R_sb).norm(), 1e-7);
    EXPECT_LT((a.omega_b - b.omega_b).norm(), 1e-6);
  }
}

TEST(PoseSpline, ReproducesConstantVelocityAndConstantRate) {
  // B-splines reproduce linear functions, and with equal increments W the cumulative SO(3) spline
  // is R_0 Exp(W t / dk) (b1 + b2 + b3 = 1 + u, b1' + b2' + b3' = 1).
  const Vec3 v(1.0, -2.0, 0.5), w(0.3, 0.2, -0.4);
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 20; ++k) {
    StampedPose p;
    p.t_s = 0.1 * k;
    p.g.T = v * p.t_s;
    p.g.R = core::Exp(w * p.t_s);
    poses.push_back(p);
  }
  const PoseSpline spline = PoseSpline::Through(poses, 0.1);
  for (double t : {0.1, 0.537, 1.0, 1.9}) {
    const SplineState s = spline.Evaluate(t);
    EXPECT_LT((s.T_sb - v * t).norm(), 1e-13) << t;
    EXPECT_LT((s.V_sb - v).norm(), 1e-12) << t;
    EXPECT_LT(s.A_sb.norm(), 1e-10) << t;
    EXPECT_LT(core::Log(s.R_sb.transpose() * core::Exp(w * t)).norm(), 1e-13) << t;
    EXPECT_LT((s.omega_b - w).norm(), 1e-12) << t;
  }
}

TEST(PoseSpline, BadInputThrows) {
  std::vector<StampedPose> poses(3);
  for (int k = 0; k < 3; ++k) poses[k].t_s = 0.1 * k;
  EXPECT_THROW(PoseSpline::Through(poses, 0.1), core::InvalidInput);  // 3 knots
  poses.resize(6);
  for (int k = 0; k < 6; ++k) poses[k].t_s = 0.1 * k;
  EXPECT_NO_THROW(PoseSpline::Through(poses, 0.1));
  EXPECT_THROW(PoseSpline::Through(poses, 0.0), core::InvalidInput);
  std::vector<core::Pose> three(3);
  EXPECT_THROW(PoseSpline(0.0, 0.1, three), core::InvalidInput);
}

/// Largest |dA/dt| of the spline over [t0, t1], by differences at spacing dt.
double MaxJerk(const PoseSpline& spline, double t0, double t1, double dt) {
  double jerk = 0.0;
  for (double t = t0; t + dt <= t1; t += dt) {
    jerk = std::max(jerk, (spline.Evaluate(t + dt).A_sb - spline.Evaluate(t).A_sb).norm() / dt);
  }
  return jerk;
}

/// Checks the sampled trajectory of a figure-eight (see SampleSplineTrajectory's comment).
void CheckSampledFigureEight(double a_m, double period_s, double duration_s) {
  const PoseSpline spline = PoseSpline::Through(FigureEight(a_m, period_s, duration_s), 0.01);
  SplineTrajectoryOptions options;
  const std::vector<TrajectorySample> t = SampleSplineTrajectory(spline, options);
  const double dt = core::ToSeconds(core::kImuPeriodNs);
  ASSERT_EQ(t.size(), static_cast<size_t>(std::floor((spline.EndS() - spline.BeginS()) / dt +
                                                     1e-9)) + 1);
  // (1) The truth is the exact integration of its IMU: the Brownian world's test and bounds
  // (Trajectory.NoiseFreeImuIntegratesToTheGroundTruth).
  const Vec3 g = options.gravity_s;
  const testing::Rk4Deviation d = testing::MaxRk4Deviation(t, dt, g, 2);
  const double max_pos = d.position, max_vel = d.velocity, max_rot = d.rotation;
  // (2) It lands on the spline's rotation and velocity at every tick (to rounding), and its
  // position departs from the spline's by the trapezoid rule's error at most: with V exact at
  // both ends of a tick and the specific force constant over it, T_k+1 - T_k is dt (V_k +
  // V_k+1) / 2 up to O(|w| dt) corrections, whose error is dt^3 |J| / 12 per tick, so after t
  // seconds at most t dt^2 max|J| / 12 (doubled for the rotation terms).
  double spline_rot = 0, spline_vel = 0, spline_pos = 0;
  const double jerk = MaxJerk(spline, spline.BeginS(), spline.EndS(), dt);
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const SplineState s = spline.Evaluate(spline.BeginS() + core::ToSeconds(t[k + 1].t_ns));
    spline_rot = std::max(spline_rot, core::Log(s.R_sb.transpose() * t[k + 1].R_sb).norm());
    spline_vel = std::max(spline_vel, (s.V_sb - t[k + 1].V_sb).norm());
    const double bound = 2.0 * core::ToSeconds(t[k + 1].t_ns) * dt * dt * jerk / 12.0 + 1e-9;
    ASSERT_LT((s.T_sb - t[k + 1].T_sb).norm(), bound) << "tick " << k + 1;
    spline_pos = std::max(spline_pos, (s.T_sb - t[k + 1].T_sb).norm());
  }
  EXPECT_LT(max_pos, 1e-6);
  EXPECT_LT(max_vel, 1e-7);
  EXPECT_LT(max_rot, 1e-9);
  EXPECT_LT(spline_rot, 1e-9);
  EXPECT_LT(spline_vel, 1e-9);
  // (3) The IMU is the analytic body rate and specific force at the tick's middle to O(dt^2):
  // relative to their ranges, far below 1 %.
  double gyro_err = 0, accel_err = 0, gyro_max = 0, accel_max = 0;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const SplineState mid =
        spline.Evaluate(spline.BeginS() + core::ToSeconds(t[k].t_ns) + 0.5 * dt);
    gyro_err = std::max(gyro_err, (t[k].gyro_b - mid.omega_b).norm());
    const Vec3 accel = mid.R_sb.transpose() * (mid.A_sb - g);
    accel_err = std::max(accel_err, (t[k].accel_b - accel).norm());
    gyro_max = std::max(gyro_max, mid.omega_b.norm());
    accel_max = std::max(accel_max, accel.norm());
  }
  EXPECT_LT(gyro_err, 1e-3 * gyro_max);
  EXPECT_LT(accel_err, 1e-3 * accel_max);
  std::printf(
      "figure-eight a = %g m, period %g s: RK4 %.2g m %.2g m/s %.2g rad; spline %.2g m (bound "
      "%.2g) %.2g m/s %.2g rad; IMU vs analytic %.2g rad/s (of %.3g) %.2g m/s^2 (of %.3g)\n",
      a_m, period_s, max_pos, max_vel, max_rot, spline_pos,
      2.0 * duration_s * dt * dt * jerk / 12.0, spline_vel, spline_rot, gyro_err, gyro_max,
      accel_err, accel_max);
}

TEST(PoseSpline, SlowFigureEightImuIntegratesToTheGroundTruth) { CheckSampledFigureEight(3, 20, 40); }

TEST(PoseSpline, FastFigureEightImuIntegratesToTheGroundTruth) { CheckSampledFigureEight(2, 3, 20); }

TEST(PoseSpline, StartOffsetAndDurationTrim) {
  const PoseSpline spline = PoseSpline::Through(FigureEight(3.0, 10.0, 10.0), 0.01);
  SplineTrajectoryOptions options;
  options.start_offset_s = 2.0;
  options.duration_s = 3.0;
  const std::vector<TrajectorySample> t = SampleSplineTrajectory(spline, options);
  ASSERT_EQ(t.size(), 1201u);  // 3 s at 400 Hz, ticks 0..1200
  const SplineState s = spline.Evaluate(spline.BeginS() + 2.0);
  EXPECT_EQ(t[0].T_sb, s.T_sb);
  EXPECT_EQ(t[0].R_sb, s.R_sb);
  options.start_offset_s = 9.99;
  EXPECT_THROW(SampleSplineTrajectory(spline, options), core::InvalidInput);
}

TEST(PoseSpline, RoundTripOfTheBrownianWorld) {
  // The default world's ground truth (80 s at 400 Hz) through TUM text (groundtruth.tum) and the
  // spline with knots at its ticks: tick k of the new trajectory is tick k + 1 of the original
  // (the spline starts one knot in). The original's inputs are a random walk held over each
  // tick; the spline's second difference of the positions at a knot is the mean of the two
  // neighbouring ticks' inputs, so away from the input's jumps the IMU differs by a blend of one
  // or two random-walk steps: per axis sigma_alpha = 0.1 m/s^2 and sigma_omega = 1e-3 rad/s, in
  // norm RMS at most sqrt(3) sigma. At the jumps (the flip rule and the position guard change an
  // input by up to twice its size) a C2 spline cannot follow a step: those ticks and two on either
  // side are left out of the bound and counted (world 0: 4461 of 31998 ticks; measured RMS
  // 4.1e-4 rad/s and 0.061 m/s^2 on the rest).
  TrajectoryOptions brownian;
  core::RandomStream rng(0, "trajectory");
  const std::vector<TrajectorySample> original = SimulateTrajectory(brownian, &rng);
  std::vector<StampedPose> poses;
  for (const TrajectorySample& s : original) {
    poses.push_back({core::ToSeconds(s.t_ns), {s.R_sb, s.T_sb}});
  }
  poses = core::ParseTum(core::FormatTum(poses), "groundtruth.tum");
  const PoseSpline spline = PoseSpline::Through(poses, MedianSpacing(poses));
  const std::vector<TrajectorySample> t = SampleSplineTrajectory(spline, {});
  ASSERT_EQ(t.size() + 2, original.size());  // ticks 1 .. N-1
  std::vector<bool> near_jump(original.size(), false);
  for (size_t k = 1; k < original.size(); ++k) {
    const bool jump = (original[k].alpha_s - original[k - 1].alpha_s).norm() > 1.0 ||
                      (original[k].omega_s - original[k - 1].omega_s).norm() > 0.01;
    for (size_t m = k > 2 ? k - 2 : 0; jump && m <= std::min(k + 2, original.size() - 1); ++m) {
      near_jump[m] = true;
    }
  }
  double gyro_ss = 0, accel_ss = 0, pos_max = 0, rot_max = 0;
  int used = 0, left_out = 0;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const TrajectorySample& o = original[k + 1];
    pos_max = std::max(pos_max, (t[k].T_sb - o.T_sb).norm());
    rot_max = std::max(rot_max, core::Log(t[k].R_sb.transpose() * o.R_sb).norm());
    if (near_jump[k + 1]) {
      ++left_out;
      continue;
    }
    gyro_ss += (t[k].gyro_b - o.gyro_b).squaredNorm();
    accel_ss += (t[k].accel_b - o.accel_b).squaredNorm();
    ++used;
  }
  const double gyro_rms = std::sqrt(gyro_ss / used), accel_rms = std::sqrt(accel_ss / used);
  std::printf("round trip: IMU RMS difference gyro %.3g rad/s, accel %.3g m/s^2 over %d ticks "
              "(%d near a jump left out); pose %.3g m, %.3g rad\n",
              gyro_rms, accel_rms, used, left_out, pos_max, rot_max);
  EXPECT_LT(gyro_rms, std::sqrt(3.0) * brownian.sigma_omega);
  EXPECT_LT(accel_rms, std::sqrt(3.0) * brownian.sigma_alpha);
  EXPECT_LT(left_out, static_cast<int>(original.size()) / 5);
  // The pose: the spline passes within dt^2 / 6 |A| of its control points (~1e-5 m here) and the
  // ground truth departs from the spline as in the figure-eight tests; the rotation likewise
  // with the angular acceleration, large at the jumps of omega.
  EXPECT_LT(pos_max, 1e-3);
  EXPECT_LT(rot_max, 1e-3);
}

}  // namespace
}  // namespace viomc::simulation
