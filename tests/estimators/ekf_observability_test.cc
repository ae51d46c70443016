/// The EKF's information along the four unobservable directions of visual-inertial odometry
/// (global position and yaw about gravity): first-estimate Jacobians
/// (EkfOptions::first_estimate_jacobians) must keep it at the prior's; Jacobians at the current
/// estimates let it grow, slightly (the known EKF inconsistency; measured in docs/ekf.md).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdio>

#include "core/so3.h"
#include "estimators/ekf/ekf.h"
#include "experiments/trial_runner.h"
#include "tests/testing/feed_trial.h"

namespace viomc::experiments {
namespace {

using Mat15x4 = Eigen::Matrix<double, 15, 4>;

constexpr double kDurationS = 10.0;  ///< s of the default world

/// The IMU error-state directions of a global translation (3) and a global yaw about gravity
/// (1) at the pose and velocity x, for right-perturbed orientation R <- R Exp(dtheta):
///   translation: dT = e_i;   yaw: dtheta = R^T e_g, dT = e_g x T, dV = e_g x V.
Mat15x4 UnobservableDirections(const core::Kinematics& x, const core::Vec3& e_g) {
  Mat15x4 N = Mat15x4::Zero();
  N.block<3, 3>(core::kPos, 0).setIdentity();
  N.block<3, 1>(core::kRot, 3) = x.R_sb.transpose() * e_g;
  N.block<3, 1>(core::kPos, 3) = e_g.cross(x.T_sb);
  N.block<3, 1>(core::kVel, 3) = e_g.cross(x.V_sb);
  return N;
}

/// Information of the 15-dof IMU marginal along N: N^T P_II^-1 N (4 x 4).
Eigen::Matrix4d InformationAlong(const Eigen::MatrixXd& P, const Mat15x4& N) {
  const Eigen::Matrix<double, 15, 15> P_II = P.topLeftCorner<15, 15>();
  return N.transpose() * P_II.llt().solve(N);
}

struct Growth {
  double max_ratio = 0.0;  ///< largest generalized eigenvalue of (info_t, info_0) over frames
  double yaw_ratio = 0.0;  ///< the same for the yaw direction alone, at the last frame
};

/// Runs the EKF over a short trial of the default world (sigma_px = assumed = 1, start drawn from
/// the prior) and measures how much information along the unobservable directions the IMU
/// marginal holds after each frame, relative to the prior's along the same directions at x0.
Growth RunAndMeasure(bool first_estimate_jacobians) {
  simulation::WorldOptions world_options;
  world_options.trajectory.duration_s = kDurationS;
  const simulation::World world = simulation::MakeWorld(world_options);
  simulation::TrialOptions trial_options;
  trial_options.corruption.sigma_px = 1.0;
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, {0, 0, 0});
  const std::vector<core::NavState> truth = simulation::GroundTruth(world, trial.imu);
  estimators::ekf::EkfOptions options;
  options.first_estimate_jacobians = first_estimate_jacobians;
  estimators::ekf::Ekf ekf(SensorsFor(world.options, trial_options, 1.0), options);
  const core::NavCovariance P0 = RunOptions{}.Prior();
  const core::NavState x0 = DrawStartState(truth[0], P0, trial.key);
  ekf.Initialize(x0, P0);
  const core::Vec3 e_g = world.options.gravity_s().normalized();

  const Mat15x4 N0 = UnobservableDirections({x0.R_sb, x0.T_sb, x0.V_sb}, e_g);
  const Eigen::Matrix4d info0 = N0.transpose() * P0.llt().solve(N0);
  // Generalized eigenvalues of (info_t, info0): info0^-1/2 info_t info0^-1/2.
  const Eigen::LLT<Eigen::Matrix4d> L0(info0);
  const Eigen::Matrix4d L0_inv = L0.matrixL().solve(Eigen::Matrix4d::Identity());
  Growth growth;
  const size_t frames = testing::FeedTrial(trial, &ekf, [&] {
    // The filter's directions: at its first estimates with FEJ (those its Jacobians map), at the
    // estimate without.
    const auto& st = ekf.state();
    const core::Kinematics x = first_estimate_jacobians
                                   ? st.imu_fej
                                   : core::Kinematics{st.imu.R_sb, st.imu.T_sb, st.imu.V_sb};
    const Eigen::Matrix4d info = InformationAlong(st.P, UnobservableDirections(x, e_g));
    const Eigen::Matrix4d ratio = L0_inv * info * L0_inv.transpose();
    growth.max_ratio =
        std::max(growth.max_ratio,
                 Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(ratio).eigenvalues().maxCoeff());
    growth.yaw_ratio = info(3, 3) / info0(3, 3);
  });
  EXPECT_GT(frames, 100u);
  return growth;
}

TEST(EkfObservability, FirstEstimateJacobiansGainNoInformationAlongYawOrPosition) {
  // Along the unobservable directions N (global position, yaw), the linearized system with FEJ
  // has Phi N_k = N_k+1 (ekf_propagator.h) and H N = 0 for every update and insertion (a
  // measurement depends only on the relative pose of its feature's group and the current body
  // pose, and both Jacobians are taken at the same first estimates). Then N^T P^-1 N can only
  // fall (process noise) from the prior's N0^T P0^-1 N0, and the IMU marginal holds at most the
  // joint's: the largest generalized eigenvalue of the two 4 x 4 informations stays <= 1 up to
  // rounding (1e-9 relative; seen: 2e-16).
  const Growth fej = RunAndMeasure(true);
  // With Jacobians at the changing estimates the update does see yaw, through the mismatch of
  // the points: measured +2.4e-5 of the prior's information in 10 s (the same over 80 s), above the
  // rounding bound, but far too little to move the yaw NEES (docs/ekf.md).
  const Growth current = RunAndMeasure(false);
  std::printf(
      "information along (position, yaw) / the prior's, largest over %g s, minus 1: FEJ %.3e "
      "(yaw at the end %.6f), current-estimate Jacobians %.3e (yaw at the end %.6f)\n",
      kDurationS, fej.max_ratio - 1.0, fej.yaw_ratio, current.max_ratio - 1.0, current.yaw_ratio);
  EXPECT_LE(fej.max_ratio, 1.0 + 1e-9);
  EXPECT_GT(current.max_ratio, 1.0 + 1e-6);
}

}  // namespace
}  // namespace viomc::experiments
