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
