/// Monte-Carlo behaviour of the EKF on the default world: consistency (NEES) over seeded trials,
/// accuracy and scale. What every estimator must do is in estimator_contract_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "evaluation/chi_square.h"
#include "evaluation/consistency.h"
#include "experiments/trial_runner.h"

namespace viomc::experiments {
namespace {

const simulation::World& DefaultWorld() {
  static const simulation::World world = simulation::MakeWorld(simulation::WorldOptions{});
  return world;
}

TrialRecord RunEkf(const simulation::TrialOptions& trial_options, uint64_t seed, double assumed) {
  const simulation::World& world = DefaultWorld();
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, {seed, 0, 0});
  return RunTrial(world, trial, "ekf", SensorsFor(world.options, trial_options, assumed),
                  estimators::EstimatorOptions{}, RunOptions{});
}

/// Mean over frames t >= 1 (frame 0 is the prior) of the average pose NEES of `sums`, and the
/// fraction of those frames inside the 95 % band of an average of `trials`.
std::pair<double, double> MeanAverageNees(const evaluation::NeesSums& sums, int trials) {
  const evaluation::ChiSquareBand band = evaluation::AverageNeesBand(6, trials);
  double mean = 0.0;
  size_t frames = 0, inside = 0;
  for (size_t t = 1; t < sums.count.size(); ++t) {
    const double a = sums.Average(t).pose;
    mean += a;
    inside += a >= band.lower && a <= band.upper;
    ++frames;
  }
  return {mean / frames, static_cast<double>(inside) / frames};
}

/// The per-frame NEES of a record.
std::vector<evaluation::Nees> NeesOf(const TrialRecord& r) {
  std::vector<evaluation::Nees> nees;
  for (size_t i = 0; i < r.estimates.size(); ++i) {
    nees.push_back(evaluation::ComputeNees(r.truth[i], r.estimates[i]));
  }
  return nees;
}

TEST(EkfTrials, ConsistentAndAccurateAtOnePixel) {
  // 20 trials at sigma_px = assumed = 1. The average pose NEES over trials at frame t is
  // chi-square(20 * 6) / 20 if the filter is consistent; the issue asks for its mean over time
  // within a factor 2 of the dimension 6, and for the fraction of frames inside the 95 % band.
  constexpr int kTrials = 20;
  simulation::TrialOptions o;
  o.corruption.sigma_px = 1.0;
  evaluation::NeesSums sums;
  double scale_sum = 0.0, ate_sum = 0.0, ate_sq = 0.0;
  int accuracy_trials = 0;
  for (int seed = 0; seed < kTrials; ++seed) {
    const TrialRecord r = RunEkf(o, seed, 1.0);
    ASSERT_FALSE(r.diverged) << "seed " << seed << ": " << r.diverged_reason;
    sums.Add(NeesOf(r));
    if (seed < 10) {  // the accuracy figures of the issue: 10 trials
      const TrialMetrics m = ComputeMetrics(r);
      scale_sum += m.scale_factor;
      ate_sum += m.ate_se3_rmse;
      ate_sq += m.ate_se3_rmse * m.ate_se3_rmse;
      ++accuracy_trials;
    }
  }
  const evaluation::ChiSquareBand band = evaluation::AverageNeesBand(6, kTrials);
  const auto [mean, inside] = MeanAverageNees(sums, kTrials);
  const double scale = scale_sum / accuracy_trials;
  const double ate_mean = ate_sum / accuracy_trials;
  const double ate_std = std::sqrt(std::max(0.0, ate_sq / accuracy_trials - ate_mean * ate_mean));
  std::printf(
      "average pose NEES over %d trials: mean over time %.3f (dimension 6), %.1f %% of "
      "frames inside the 95 %% band [%.3f, %.3f]\n",
      kTrials, mean, 100.0 * inside, band.lower, band.upper);
  std::printf("10 trials: ATE (se3) %.4f +- %.4f m, mean scale factor %.5f\n", ate_mean, ate_std,
              scale);
  EXPECT_GT(mean, 3.0);
  EXPECT_LT(mean, 12.0);
  EXPECT_GT(scale, 0.95);
  EXPECT_LT(scale, 1.05);
  EXPECT_LT(ate_mean, 0.1);  // centimetres, not decimetres
}

TEST(EkfTrials, ConsistentAndAccurateAtQuarterPixel) {
  // Issue 17's regression: 20 trials at sigma_px = assumed = 0.25, where the XIVO-style insertion
  // (--ekf.insertion subfilter --ekf.candidate-order confident) is overconfident (mean average
  // pose NEES 30 over the first 4 of these trials). With the joint insertion the mean over time of
  // the 20-trial average pose NEES must lie inside that average's 95 % band, [4.58, 7.61]
  // (chi-square(120) / 20). Long (80 s trials): excluded from the sanitizer run with
  // ConsistentAndAccurateAtOnePixel.
  constexpr int kTrials = 20;
  simulation::TrialOptions o;
  o.corruption.sigma_px = 0.25;
  evaluation::NeesSums sums;
  for (int seed = 0; seed < kTrials; ++seed) {
    const TrialRecord r = RunEkf(o, seed, 0.25);
    ASSERT_FALSE(r.diverged) << "seed " << seed << ": " << r.diverged_reason;
    sums.Add(NeesOf(r));
  }
  const evaluation::ChiSquareBand band = evaluation::AverageNeesBand(6, kTrials);
  const auto [mean, inside] = MeanAverageNees(sums, kTrials);
  std::printf("0.25 px: mean average pose NEES %.3f, %.1f %% of frames inside [%.3f, %.3f]\n", mean,
              100.0 * inside, band.lower, band.upper);
  EXPECT_GE(mean, band.lower);
  EXPECT_LE(mean, band.upper);
}

}  // namespace
}  // namespace viomc::experiments
