/// The smoother on whole simulated trials through the factory and the trial runner: accuracy
/// over 10 seeded trials of the default world, and `viomc run --estimator swf` end to end (its
/// files; bad options are one line and exit 2). What every estimator must do is in
/// estimator_contract_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include "core/errors.h"
#include "estimators/estimator.h"
#include "estimators/swf/swf.h"
#include "evaluation/chi_square.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"
#include "tests/experiments/run_viomc.h"
#include "tests/testing/displaced_track.h"
#include "tests/testing/feed_trial.h"
#include "tests/testing/reference_run.h"

namespace viomc::estimators::swf {
namespace {

struct TrialResult {
  experiments::TrialMetrics metrics;
  size_t frames = 0;
};

/// Runs the trials of `keys` of one setting on `world`, two at a time (trials are independent).
std::vector<TrialResult> RunTrials(const simulation::World& world,
                                   const simulation::TrialOptions& trial_options,
                                   double assumed_sigma_px,
                                   const std::vector<simulation::TrialKey>& keys) {
  std::vector<TrialResult> results(keys.size());
  const SensorModel sensors =
      experiments::SensorsFor(world.options, trial_options, assumed_sigma_px);
  size_t next = 0;
  std::mutex mutex;
  auto worker = [&] {
    for (;;) {
      size_t i;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next == keys.size()) return;
        i = next++;
      }
      const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, keys[i]);
      const experiments::TrialRecord record = experiments::RunTrial(
          world, trial, "swf", sensors, EstimatorOptions{}, experiments::RunOptions{});
      results[i].metrics = experiments::ComputeMetrics(record);
      results[i].frames = record.estimates.size();
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  return results;
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

double Std(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

/// ATE (se3, m) of the reference run: `viomc run --estimator swf --sigma-px 1
/// --assumed-sigma-px 1 --seed S` for S = 1000-1019 (keys (S, 0, 0), disjoint from the test's
/// seeds 0-9), mean and sample std of metrics.json's ate_se3_rmse (docs/testing.md).
constexpr testing::ReferenceRun kSwfReference{0.002332, 0.000315, 20};

/// Mean over trials of the per-trial mean pose NEES, and the band it must lie in: with equal
/// frame counts it is the mean over time of the average over trials, whose value at a frame is
/// chi-square(trials * 6) / trials for a consistent smoother (AverageNeesBand, 95 %).
void ExpectPoseNeesInBand(const std::vector<TrialResult>& results) {
  std::vector<double> nees;
  for (const TrialResult& r : results) nees.push_back(r.metrics.nees_pose_mean);
  const evaluation::ChiSquareBand band =
      evaluation::AverageNeesBand(6, static_cast<int>(results.size()));
  std::printf("%zu trials: mean pose NEES %.3f, band [%.3f, %.3f]\n", results.size(), Mean(nees),
              band.lower, band.upper);
  EXPECT_GE(Mean(nees), band.lower);
  EXPECT_LE(Mean(nees), band.upper);
}

TEST(SwfTrials, TenTrialsOfTheDefaultWorldAreAccurate) {
  // Seeds 0-9 at sigma_px = assumed = 1. ATE: the mean must stay under MeanBound(kSwfReference,
  // 10) = 2.332 + 3 * 0.315 * sqrt(1/10 + 1/20) = 2.698 mm (measured 2.37 mm; the fixed-lag
  // smoother, the default before session 12, had 14.66 mm against 19.19). NEES: the mean pose
  // NEES must lie in AverageNeesBand(6, 10) = [4.05, 8.33] (measured 7.32; 6.92 before).
  const simulation::World world = simulation::MakeWorld(simulation::WorldOptions{});
  simulation::TrialOptions options;
  options.corruption.sigma_px = 1.0;
  std::vector<simulation::TrialKey> keys;
  for (uint64_t seed = 0; seed < 10; ++seed) keys.push_back({seed, 0, 0});
  const std::vector<TrialResult> results = RunTrials(world, options, 1.0, keys);
  std::vector<double> ate, scale, time;
  for (size_t i = 0; i < results.size(); ++i) {
    const experiments::TrialMetrics& m = results[i].metrics;
    EXPECT_FALSE(m.diverged) << "seed " << i << ": " << m.diverged_reason;
    EXPECT_EQ(results[i].frames, world.frames.size()) << "seed " << i;
    ate.push_back(m.ate_se3_rmse);
    scale.push_back(m.scale_factor);
    time.push_back(m.wall_time_s);
    std::printf("seed %zu: ATE (se3) %.5f m, scale %.4f, NEES pose %.2f, %.2f s\n", i,
                m.ate_se3_rmse, m.scale_factor, m.nees_pose_mean, m.wall_time_s);
  }
  const double bound = testing::MeanBound(kSwfReference, static_cast<int>(ate.size()));
  std::printf(
      "10 trials: ATE (se3) %.5f +- %.5f m (mean +- std, max %.5f; bound %.5f), scale %.4f +- "
      "%.4f, %.2f s per trial\n",
      Mean(ate), Std(ate), *std::max_element(ate.begin(), ate.end()), bound, Mean(scale),
      Std(scale), Mean(time));
  EXPECT_GE(Mean(scale), 0.95);
  EXPECT_LE(Mean(scale), 1.05);
  EXPECT_LT(Mean(ate), bound);
  ExpectPoseNeesInBand(results);
}

TEST(SwfTrials, ConsistentAtTwoPixels) {
  // sigma_px = assumed = 2 on 20 s of the default world, 6 trials (keys (22, 1, trial): a
  // setting of its own). Every other smoother trial runs at 1 px, where a pixel residual left
  // unweighted equals the right (pi(h) - uv) / sigma; at 2 px that makes the smoother 4x
  // overconfident in its pixels and the mean pose NEES leaves the 6-trial band
  // AverageNeesBand(6, 6) = [3.56, 9.07] (95 %): measured 8.64 (the fixed-lag smoother, the
  // default before session 12: 7.20, unweighted 16.9). (Weighting by 1 / sigma^2, 4x
  // underconfident, gave 5.59: the smoother's pose NEES is not that sensitive to it,
  // ReprojectionFactor.ResidualIsThePixelErrorOverSigma rules it out.)
  // Excluded from the sanitizer run (~70 s of CPU in Release).
  simulation::WorldOptions world_options;
  world_options.trajectory.duration_s = 20.0;
  const simulation::World world = simulation::MakeWorld(world_options);
  simulation::TrialOptions options;
  options.corruption.sigma_px = 2.0;
  std::vector<simulation::TrialKey> keys;
  for (uint64_t trial = 0; trial < 6; ++trial) keys.push_back({22, 1, trial});
  const std::vector<TrialResult> results = RunTrials(world, options, 2.0, keys);
  for (size_t i = 0; i < results.size(); ++i) {
    EXPECT_FALSE(results[i].metrics.diverged) << "trial " << i;
    std::printf("trial %zu: ATE (se3) %.5f m, NEES pose %.2f\n", i, results[i].metrics.ate_se3_rmse,
                results[i].metrics.nees_pose_mean);
  }
  ExpectPoseNeesInBand(results);
}

/// The window's landmark counts after each frame of a short noise-free trial of the default
/// world fed to a smoother with these options.
struct LandmarkCounts {
  int most_in_window = 0;
  int initialized = 0;
};

LandmarkCounts FeedShortTrial(const SwfOptions& options) {
  const simulation::World world = simulation::MakeWorld(simulation::WorldOptions{});
  const simulation::TrialData trial = simulation::MakeTrial(world, simulation::TrialOptions{}, {});
  Swf swf(experiments::SensorsFor(world.options, simulation::TrialOptions{}, 1.0), options);
  swf.Initialize(simulation::GroundTruth(world, trial.imu)[0], experiments::RunOptions{}.Prior());
  LandmarkCounts counts;
  testing::FeedTrialUntil(trial, 6'000'000'000, &swf, [&] {
    counts.most_in_window = std::max(counts.most_in_window, swf.WindowLandmarks());
  });
  counts.initialized = swf.Stats().features_initialized;
  return counts;
}

TEST(SwfWindow, EndedTracksFreeTheirLandmarkSlotsAtOnce) {
  // With 10 landmarks allowed, the fixed-lag window (landmarks leave with their anchor) never
  // holds more than 10; with free_ended_landmarks the landmarks of ended tracks (still in the
  // window with their sightings) stop counting, so the window holds more than 10 (at most 20,
  // its room) and more tracks become landmarks over the same frames.
  SwfOptions options = SwfOptions::FixedLagOdometry();
  options.max_landmarks = 10;
  const LandmarkCounts held = FeedShortTrial(options);
  options.free_ended_landmarks = true;
  const LandmarkCounts freed = FeedShortTrial(options);
  EXPECT_EQ(held.most_in_window, 10);
  EXPECT_GT(freed.most_in_window, 10);
  EXPECT_LE(freed.most_in_window, 20);
  EXPECT_GT(freed.initialized, held.initialized);
  std::printf("landmarks: at most %d in the window, %d initialized; freed: %d, %d\n",
              held.most_in_window, held.initialized, freed.most_in_window, freed.initialized);
}

TEST(SwfWindow, TheGateEndsATrackAfterItsFramesToEndInARow) {
  // A sighting 40 px off (40 sigma: far past the 2-dof 0.997 quantile, 3.4 sigma, whatever the
  // Huber loss leaves of the solve's pull) fails the post-solve gate. With
  // gate_frames_to_end_track 1 (XIVO's rule) one such frame ends the track; with 2 (the
  // default) one frame does not (the clean frames after it reset the count), two in a row do;
  // with 0 nothing ends it. Landmarks in the prior (the default), so that no landmark leaves with
  // its anchor meanwhile (30 landmarks: the prior's dense landmark block is slow).
  SwfOptions options;
  options.max_landmarks = 30;
  testing::ExpectTheGateEndsATrackAfterItsFramesToEndInARow<Swf>(
      options, [](const Swf& swf, int64_t track) { return swf.LandmarkTracked(track); });
}

/// A smoother whose landmarks outlive their anchor (`kept`) against one whose landmarks leave
/// with it (`base`), over the same frames: fewer tracks have to be triangulated again, and the
/// window is never short of landmarks because of it.
void ExpectLandmarksOutliveTheirAnchor(const SwfOptions& base, const SwfOptions& kept) {
  const LandmarkCounts restarted = FeedShortTrial(base);
  const LandmarkCounts outlived = FeedShortTrial(kept);
  EXPECT_LT(outlived.initialized, restarted.initialized);
  EXPECT_GE(outlived.most_in_window, restarted.most_in_window);
  std::printf("initialized: %d restarting, %d kept\n", restarted.initialized, outlived.initialized);
}

TEST(SwfWindow, ReanchoredLandmarksOutliveTheirAnchor) {
  SwfOptions options = SwfOptions::FixedLagOdometry();
  options.reanchor_landmarks = true;
  ExpectLandmarksOutliveTheirAnchor(SwfOptions::FixedLagOdometry(), options);
}

TEST(SwfWindow, LandmarksInThePriorOutliveTheirAnchor) {
  // Anchored in a constant copy, a landmark stays one variable while states leave. (30
  // landmarks, not 100: the prior's dense landmark block makes the smoother ~8x slower.) Only
  // this one change against the fixed-lag smoother, whose keyframes are the same.
  SwfOptions options = SwfOptions::FixedLagOdometry();
  options.max_landmarks = 30;
  SwfOptions kept = options;
  kept.landmarks_in_prior = true;
  ExpectLandmarksOutliveTheirAnchor(options, kept);
}

TEST(SwfWindow, NonKeyframesWaitTheirLagThenLeaveIntoThePrior) {
  // marginalize_non_keyframes: a non-keyframe is not dropped by the next frame but stays for
  // non_keyframe_lag frames' solves, so with lag L the window holds at most K + L - 1 states
  // after a frame (K keyframes and newest as without it, plus the L - 1 non-keyframes waiting)
  // and, with L > 1, more than K at times; with L = 1 never more than K. 3 s of the default
  // world, 30 landmarks (the prior's dense landmark block is slow), keyframes by 10 px of
  // parallax (by default every frame is one, and there is no non-keyframe).
  for (const int lag : {1, 3}) {
    SwfOptions options;
    options.min_keyframe_parallax_px = 10.0;
    options.max_landmarks = 30;
    options.landmarks_in_prior = true;
    options.marginalize_non_keyframes = true;
    options.non_keyframe_lag = lag;
    const simulation::World world = simulation::MakeWorld(simulation::WorldOptions{});
    const simulation::TrialData trial =
        simulation::MakeTrial(world, simulation::TrialOptions{}, {});
    Swf swf(experiments::SensorsFor(world.options, simulation::TrialOptions{}, 1.0), options);
    swf.Initialize(simulation::GroundTruth(world, trial.imu)[0], experiments::RunOptions{}.Prior());
    int most = 0;
    testing::FeedTrialUntil(trial, 3'000'000'000, &swf, [&] {
      most = std::max(most, swf.WindowStates());
      ASSERT_TRUE(swf.Latest().x.T_sb.allFinite());
    });
    EXPECT_LE(most, options.window_size + lag - 1) << "lag " << lag;
    if (lag == 1) {
      EXPECT_EQ(most, options.window_size);
    } else {
      EXPECT_GT(most, options.window_size);
    }
  }
}

TEST(SwfTrials, FactoryMakesTheSmootherAndRejectsBadOptions) {
  EXPECT_NE(std::find(EstimatorNames().begin(), EstimatorNames().end(), "swf"),
            EstimatorNames().end());
  EstimatorOptions options;
  EXPECT_NE(dynamic_cast<Swf*>(MakeEstimator("swf", SensorModel{}, options).get()), nullptr);
  options.swf = SwfOptions::FixedLagOdometry();  // the smoother before issue 16's default
  EXPECT_NE(dynamic_cast<Swf*>(MakeEstimator("swf", SensorModel{}, options).get()), nullptr);
  EXPECT_FALSE(options.swf.landmarks_in_prior);
  EXPECT_EQ(options.swf.gate_frames_to_end_track, 1);
  options.swf.window_size = 1;
  try {
    MakeEstimator("swf", SensorModel{}, options);
    FAIL() << "window-size 1 accepted";
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--swf.window-size must be in", 0), 0u) << e.what();
  }
  std::string why;
  options = EstimatorOptions{};
  options.swf.loss = static_cast<Loss>(7);  // not an enumerator
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why.rfind("swf.loss must be", 0), 0u) << why;
  options = EstimatorOptions{};
  options.swf.landmarks_in_prior = true;
  options.swf.marginalize = false;  // the landmarks would have no prior to live in
  try {
    MakeEstimator("swf", SensorModel{}, options);
    FAIL() << "landmarks-in-prior without marginalize accepted";
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--swf.landmarks-in-prior needs marginalize", 0), 0u)
        << e.what();
  }
  options = EstimatorOptions{};
  options.swf = SwfOptions::FixedLagOdometry();
  options.swf.marginalize_non_keyframes = true;  // needs a prior that holds landmarks
  try {
    MakeEstimator("swf", SensorModel{}, options);
    FAIL() << "marginalize-non-keyframes without landmarks-in-prior accepted";
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("--swf.marginalize-non-keyframes needs landmarks-in-prior", 0),
        0u)
        << e.what();
  }
  options = EstimatorOptions{};
  options.swf.first_estimate_landmarks = true;  // transport needs them at their current values
  try {
    MakeEstimator("swf", SensorModel{}, options);
    FAIL() << "transport-null-space with first-estimate landmarks accepted";
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--swf.transport-null-space needs landmarks-in-prior", 0),
              0u)
        << e.what();
  }
}

TEST(SwfCli, RunWritesTheEkfFilesAndTheSolverLog) {
  const std::string out = testing::TempPath("swf_run");
  const testing::RunResult r =
      testing::RunViomc("run --estimator swf --duration 3 --sigma-px 1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"estimate.tum", "states.csv", "metrics.json", "solver.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  std::ifstream solver(out + "/solver.csv");
  std::string header;
  std::getline(solver, header);
  EXPECT_EQ(header.rfind("timestamp_ns,iterations,solve_time_s,frame_time_s", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(solver, line);) rows += !line.empty();
  EXPECT_EQ(rows, 76);  // frames at 0, 0.04, ..., 3 s
}

TEST(SwfCli, BadOptionsAreOneLineAndExitTwo) {
  for (const std::string& bad :
       {std::string("--swf.window-size 1"), std::string("--swf.loss l1"),
        std::string("--swf.linear-solver cg"), std::string("--swf.max-iterations abc")}) {
    const std::string out = testing::TempPath("swf_bad");
    const testing::RunResult r =
        testing::RunViomc("run --estimator swf --duration 1 --out " + out + " " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("swf."), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
  }
}

}  // namespace
}  // namespace viomc::estimators::swf
