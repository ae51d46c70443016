/// The trial runner's start state: a draw of N(truth, P0) per trial, reproducible from its key;
/// a diverged trial's record ends at the frame where it diverged.
#include "experiments/trial_runner.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>

#include "core/so3.h"
#include "evaluation/consistency.h"
#include "simulation/scenario.h"

namespace viomc::experiments {
namespace {

core::NavState Truth() {
  core::NavState x;
  x.R_sb = core::Exp(core::Vec3(0.3, -0.2, 1.0));
  x.T_sb = core::Vec3(1.0, 2.0, -0.5);
  x.V_sb = core::Vec3(0.5, -1.0, 0.2);
  x.b_g = core::Vec3(1e-3, -2e-3, 5e-4);
  x.b_a = core::Vec3(0.01, 0.02, -0.03);
  return x;
}

/// The error of x against the truth in the error-state order (StateError's first 9, then biases).
Eigen::Matrix<double, 15, 1> ErrorOf(const core::NavState& truth, const core::NavState& x) {
  Eigen::Matrix<double, 15, 1> e;
  e << evaluation::StateError(truth, x), x.b_g - truth.b_g, x.b_a - truth.b_a;
  return e;
}

TEST(TrialRunner, StartStateDrawsHaveThePriorsMeanAndCovariance) {
  // Over N trial keys, the sample mean of e is 0 within 5 standard errors (sqrt(P_ii / N)) and
  // the whitened sample covariance L^-1 S L^-T is I within 5 sampling stds (sqrt(2 / N) on the
  // diagonal, 1 / sqrt(N) off it). P0 is the default diagonal prior with one correlated pair
  // added, so that the Cholesky factor's use is checked too.
  constexpr int kTrials = 20000;
  core::NavCovariance P0 = RunOptions{}.Prior();
  P0(core::kPos, core::kVel) = P0(core::kVel, core::kPos) = 0.5e-6;
  const core::NavState truth = Truth();
  Eigen::Matrix<double, 15, 1> sum = Eigen::Matrix<double, 15, 1>::Zero();
  core::NavCovariance S = core::NavCovariance::Zero();
  for (int k = 0; k < kTrials; ++k) {
    const simulation::TrialKey key{3, 1, static_cast<uint64_t>(k)};
    const Eigen::Matrix<double, 15, 1> e = ErrorOf(truth, DrawStartState(truth, P0, key));
    sum += e;
    S += e * e.transpose();
  }
  const Eigen::Matrix<double, 15, 1> mean = sum / kTrials;
  S /= kTrials;
  for (int i = 0; i < 15; ++i) {
    EXPECT_LT(std::abs(mean(i)), 5.0 * std::sqrt(P0(i, i) / kTrials)) << i;
  }
  const core::NavCovariance L = P0.llt().matrixL();
  const core::NavCovariance W = L.triangularView<Eigen::Lower>().solve(
                                    L.triangularView<Eigen::Lower>().solve(S).transpose()) -
                                core::NavCovariance::Identity();
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) {
      EXPECT_LT(std::abs(W(i, j)), (i == j ? 5.0 * std::sqrt(2.0) : 5.0) / std::sqrt(kTrials))
          << i << ", " << j;
    }
  }
}

TEST(TrialRunner, StartStateDrawIsReproducibleFromItsKeyAlone) {
  const core::NavState truth = Truth();
  const core::NavCovariance P0 = RunOptions{}.Prior();
  const core::NavState a = DrawStartState(truth, P0, {0, 2, 5});
  const core::NavState b = DrawStartState(truth, P0, {0, 2, 5});
  EXPECT_EQ(ErrorOf(truth, a), ErrorOf(truth, b));  // bit for bit
  EXPECT_NE(ErrorOf(truth, a), ErrorOf(truth, DrawStartState(truth, P0, {0, 2, 6})));
  EXPECT_NE(ErrorOf(truth, a), ErrorOf(truth, DrawStartState(truth, P0, {0, 3, 5})));
  EXPECT_NE(ErrorOf(truth, a), ErrorOf(truth, DrawStartState(truth, P0, {1, 2, 5})));
}

TEST(TrialRunner, ADivergedTrialEndsAtTheFrameWhereItDiverged) {
  // The frame of a divergence is what trials.csv's `frames` says (docs/design.md 7.3): the
  // record holds every frame up to and including the first whose check failed, and no more, so
  // that frame is number frames - 1. A 1 cm threshold is crossed within a few seconds by the
  // default EKF at 1 px (its error grows from the 1 mm prior), well before the 4 s trial ends
  // (measured: at frame 68 of 101, 10.7 mm; the seed is fixed, so this is the same every run).
  simulation::WorldOptions world_options;
  world_options.trajectory.duration_s = 4.0;
  const simulation::World world = simulation::MakeWorld(world_options);
  simulation::TrialOptions trial_options;
  trial_options.corruption.sigma_px = 1.0;
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, {0, 0, 0});
  RunOptions run;
  run.divergence_position_m = 0.01;
  const TrialRecord r = RunTrial(world, trial, "ekf", SensorsFor(world.options, trial_options, 1.0),
                                 estimators::EstimatorOptions{}, run);
  ASSERT_TRUE(r.diverged);
  EXPECT_EQ(r.divergence, Divergence::kPositionError);
  const size_t frames = r.estimates.size();
  std::printf("diverged at frame %zu of %zu: %s\n", frames - 1, trial.frames.size(),
              r.diverged_reason.c_str());
  ASSERT_GE(frames, 2u);
  ASSERT_LT(frames, trial.frames.size()) << "the trial must stop early";
  EXPECT_EQ(static_cast<size_t>(ComputeMetrics(r).frames), frames);
  for (size_t i = 0; i < frames; ++i) {
    EXPECT_EQ(r.estimates[i].x.t_ns, trial.frames[i].t_ns) << "frame " << i;
    const double error = (r.estimates[i].x.T_sb - r.truth[i].T_sb).norm();
    if (i + 1 < frames) {
      EXPECT_LE(error, run.divergence_position_m) << "frame " << i << " of " << frames;
    } else {
      EXPECT_GT(error, run.divergence_position_m) << "the last frame is the diverged one";
    }
  }
}

}  // namespace
}  // namespace viomc::experiments
