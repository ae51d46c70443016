/// Monte-Carlo behaviour of the EKF on the default world: consistency (NEES) over seeded trials,
/// accuracy and scale. What every estimator must do is in estimator_contract_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/time.h"
#include "estimators/ekf/ekf.h"
#include "evaluation/chi_square.h"
#include "evaluation/consistency.h"
#include "experiments/trial_runner.h"
#include "tests/testing/feed_trial.h"
#include "tests/testing/reference_run.h"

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

/// Asserts that the mean over time of the average pose NEES of `trials` trials lies inside that
/// average's 95 % chi-square band (printing both, with `label`).
void ExpectMeanAverageNeesInBand(const evaluation::NeesSums& sums, int trials, const char* label) {
  const evaluation::ChiSquareBand band = evaluation::AverageNeesBand(6, trials);
  const auto [mean, inside] = MeanAverageNees(sums, trials);
  std::printf("%s: mean average pose NEES %.3f, %.1f %% of frames inside [%.3f, %.3f]\n", label,
              mean, 100.0 * inside, band.lower, band.upper);
  EXPECT_GE(mean, band.lower);
  EXPECT_LE(mean, band.upper);
}

/// The per-frame NEES of a record.
std::vector<evaluation::Nees> NeesOf(const TrialRecord& r) {
  std::vector<evaluation::Nees> nees;
  for (size_t i = 0; i < r.estimates.size(); ++i) {
    nees.push_back(evaluation::ComputeNees(r.truth[i], r.estimates[i]));
  }
  return nees;
}

/// Trials of the 1 px test whose ATE is checked (seeds 0-9).
constexpr int kAccuracyTrials = 10;

/// ATE (se3, m) of the reference run: `viomc run --estimator ekf --sigma-px 1
/// --assumed-sigma-px 1 --seed S` for S = 1000-1039 (keys (S, 0, 0), disjoint from the test's
/// seeds 0-9), mean and sample std of metrics.json's ate_se3_rmse (docs/testing.md).
constexpr testing::ReferenceRun kEkfReference{0.002977, 0.000492, 40};

/// The master seed of the 2 px test's trials.
constexpr uint64_t kTwoPixelSeed = 22;

TEST(EkfTrials, ConsistentAndAccurateAtOnePixel) {
  // 20 trials at sigma_px = assumed = 1 (keys (seed, 0, 0), seed 0-19). If the filter is
  // consistent, 20 times the average pose NEES at frame t is chi-square(20 * 6), so that average
  // lies in AverageNeesBand(6, 20) = [4.58, 7.61] at 95 %; its mean over time must lie there too
  // (measured 6.28). ATE: the mean over seeds 0-9 must stay under MeanBound(kEkfReference, 10) =
  // 3.38 + 3 * 0.515 * sqrt(1/10 + 1/40) = 3.92 mm (measured 3.17 mm; the old bound was 0.1 m).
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
    if (seed < kAccuracyTrials) {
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
  std::printf("%d trials: ATE (se3) %.5f +- %.5f m (bound %.5f m), mean scale factor %.5f\n",
              accuracy_trials, ate_mean, ate_std,
              testing::MeanBound(kEkfReference, accuracy_trials), scale);
  EXPECT_GE(mean, band.lower);
  EXPECT_LE(mean, band.upper);
  EXPECT_GT(scale, 0.95);
  EXPECT_LT(scale, 1.05);
  EXPECT_LT(ate_mean, testing::MeanBound(kEkfReference, accuracy_trials));
}

TEST(EkfTrials, ConsistentAtTwoPixels) {
  // sigma_px = assumed = 2 on 20 s of the default world, 8 trials (keys (22, 1, trial): a
  // setting of its own, not the 1 px test's draws). Every other consistency test runs at 1 px,
  // where a pixel noise covariance R = sigma I (the standard deviation used as the variance)
  // equals sigma^2 I; at 2 px it makes the filter 2x overconfident in its pixels, and the
  // mean pose NEES leaves the 8-trial band AverageNeesBand(6, 8) = [3.84, 8.63] (95 %):
  // measured 7.03 with sigma^2, 10.18 with R = sigma I (mutant in tests/mutants.txt).
  // Excluded from the sanitizer run with the other EkfTrials.Consistent* (5 s of CPU in Release).
  constexpr int kTrials = 8;
  simulation::WorldOptions world_options;
  world_options.trajectory.duration_s = 20.0;
  const simulation::World world = simulation::MakeWorld(world_options);
  simulation::TrialOptions o;
  o.corruption.sigma_px = 2.0;
  evaluation::NeesSums sums;
  for (int i = 0; i < kTrials; ++i) {
    const simulation::TrialData trial =
        simulation::MakeTrial(world, o, {kTwoPixelSeed, 1, static_cast<uint64_t>(i)});
    const TrialRecord r = RunTrial(world, trial, "ekf", SensorsFor(world.options, o, 2.0),
                                   estimators::EstimatorOptions{}, RunOptions{});
    ASSERT_FALSE(r.diverged) << "trial " << i << ": " << r.diverged_reason;
    sums.Add(NeesOf(r));
  }
  ExpectMeanAverageNeesInBand(sums, kTrials, "2 px");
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
  ExpectMeanAverageNeesInBand(sums, kTrials, "0.25 px");
}

/// The log-depth NEES of the features as they entered the state, over trials of `world`.
struct InsertionNees {
  double mean = 0.0;     ///< mean over features of (w - w_true)^2 / var(w)
  double above_9 = 0.0;  ///< fraction of features with NEES > 9 (0.27 % for a consistent one)
  size_t features = 0;
};

InsertionNees InsertionLogDepthNees(const simulation::World& world,
                                    const estimators::ekf::EkfOptions& options, double sigma_px,
                                    int trials) {
  // Truth: each track's point (the perfect tracker's bookkeeping) in the true camera at the time
  // of the feature's group.
  std::unordered_map<int64_t, int> point_of_track;
  for (const simulation::PerfectFrame& f : world.frames) {
    for (const simulation::PerfectObservation& o : f.observations) {
      point_of_track.emplace(o.track_id, o.point_id);
    }
  }
  simulation::TrialOptions trial_options;
  trial_options.corruption.sigma_px = sigma_px;
  const estimators::SensorModel sensors = SensorsFor(world.options, trial_options, sigma_px);
  InsertionNees nees;
  size_t above_9 = 0;
  for (int seed = 0; seed < trials; ++seed) {
    const simulation::TrialData trial =
        simulation::MakeTrial(world, trial_options, {static_cast<uint64_t>(seed), 0, 0});
    estimators::ekf::Ekf ekf(sensors, options);
    const std::vector<core::NavState> truth = simulation::GroundTruth(world, trial.imu);
    const core::NavCovariance P0 = RunOptions{}.Prior();
    ekf.Initialize(DrawStartState(truth[0], P0, trial.key), P0);
    testing::FeedTrial(trial, &ekf, [] {});
    for (const estimators::ekf::InsertedFeature& f : ekf.inserted()) {
      const core::NavState& x = truth[f.anchor_t_ns / core::kImuPeriodNs];
      const core::Pose g_sc = core::Pose{x.R_sb, x.T_sb} * sensors.g_bc;
      const core::Vec3 X_c = g_sc.Inverse() * world.points[point_of_track.at(f.track_id)];
      const double e = f.log_depth - std::log(X_c.z());
      const double d2 = e * e / f.log_depth_var;
      nees.mean += d2;
      above_9 += d2 > 9.0;
      ++nees.features;
    }
  }
  nees.mean /= nees.features;
  nees.above_9 = static_cast<double>(above_9) / nees.features;
  return nees;
}

TEST(EkfTrials, InsertedFeaturesHaveAConsistentLogDepth) {
  // Issue 17's mechanism at low noise: the XIVO-style insertion (subfilter, confident first)
  // gives features a log depth whose variance ignores the pose errors, and picks the
  // overconfident ones (log-depth NEES 9.2 of 1 at 0.25 px in the issue); the joint insertion
  // gives the linear-Gaussian posterior (EkfInsertion.*), so its NEES is ~1. Features inserted
  // at one frame share the pose errors, so they are not independent draws: the bound is the
  // issue's 30 % around the dimension, not the chi-square band of the feature count.
  // 20 s of the default world, 4 trials.
  simulation::WorldOptions world_options;
  world_options.trajectory.duration_s = 20.0;
  const simulation::World world = simulation::MakeWorld(world_options);
  estimators::ekf::EkfOptions joint, xivo;
  xivo.insertion = estimators::ekf::Insertion::kSubfilter;
  xivo.candidate_order = estimators::ekf::CandidateOrder::kConfident;
  for (double sigma : {0.25, 1.0, 2.5}) {
    const InsertionNees a = InsertionLogDepthNees(world, joint, sigma, 4);
    const InsertionNees b = InsertionLogDepthNees(world, xivo, sigma, 4);
    std::printf(
        "%.2f px: insertion log-depth NEES joint %.3f (%zu features, %.1f %% > 9), subfilter "
        "%.3f (%zu, %.1f %% > 9)\n",
        sigma, a.mean, a.features, 100.0 * a.above_9, b.mean, b.features, 100.0 * b.above_9);
    EXPECT_GT(a.mean, 0.7) << sigma;
    EXPECT_LT(a.mean, 1.3) << sigma;
  }
}

}  // namespace
}  // namespace viomc::experiments
