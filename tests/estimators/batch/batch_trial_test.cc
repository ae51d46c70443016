/// `batch` on a short trial: the smoothed trajectory replaces the causal one in the record, beats
/// its own causal pass, and carries positive definite covariances.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "estimators/estimator_options.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"

namespace viomc::estimators {
namespace {

TEST(BatchTrial, SmoothsBetterThanItsCausalPassWithPositiveDefiniteCovariances) {
  simulation::WorldOptions w;
  w.trajectory.duration_s = 5.0;
  const simulation::World world = simulation::MakeWorld(w);
  simulation::TrialOptions o;
  o.corruption.sigma_px = 1.0;
  const simulation::TrialData trial = simulation::MakeTrial(world, o, {1, 0, 0});
  const SensorModel sensors = experiments::SensorsFor(world.options, o, 1.0);
  const EstimatorOptions options;
  const experiments::TrialRecord batch =
      experiments::RunTrial(world, trial, "batch", sensors, options, experiments::RunOptions{});
  const experiments::TrialRecord ekf =
      experiments::RunTrial(world, trial, "ekf", sensors, options, experiments::RunOptions{});
  ASSERT_FALSE(batch.diverged);
  EXPECT_TRUE(batch.smoothed);
  EXPECT_FALSE(ekf.smoothed);
  ASSERT_EQ(batch.estimates.size(), world.frames.size());
  for (const core::NavEstimate& e : batch.estimates) {
    ASSERT_EQ(Eigen::LLT<core::NavCovariance>(e.P).info(), Eigen::Success);
  }
  const experiments::TrialMetrics b = experiments::ComputeMetrics(batch);
  const experiments::TrialMetrics c = experiments::ComputeMetrics(ekf);
  std::printf("5 s, 1 px: ATE batch %.3g m, ekf %.3g m; pose NEES batch %.3g\n", b.ate_se3_rmse,
              c.ate_se3_rmse, b.nees_pose_mean);
  // The batch uses every measurement of the trial, the filter only the past ones and a subset
  // of the features: its error is the larger one (measured: 1.5 mm against 2.4 mm here, 0.5 mm
  // against 3.9 mm over 10 s at trial seed 0).
  EXPECT_LT(b.ate_se3_rmse, c.ate_se3_rmse);
}

}  // namespace
}  // namespace viomc::estimators
