#include "evaluation/trajectory_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/random.h"

namespace viomc::evaluation {
namespace {

using core::Pose;
using core::StampedPose;

constexpr double kRadToDeg = 180.0 / M_PI;

/// A smooth 3-D trajectory at `rate_hz` for `duration_s`: a tilted figure-eight with turning yaw.
std::vector<StampedPose> Figure8(double rate_hz = 25.0, double duration_s = 20.0) {
  std::vector<StampedPose> poses;
  const int n = static_cast<int>(duration_s * rate_hz);
  for (int k = 0; k < n; ++k) {
    const double t = k / rate_hz;
    StampedPose p;
    p.t_s = t;
    p.g.T = Vec3(4.0 * std::sin(0.3 * t), 2.0 * std::sin(0.6 * t), 0.5 * std::cos(0.2 * t));
    p.g.R = core::Exp(Vec3(0.1 * std::sin(0.5 * t), 0.05 * t, 0.4 * t));
    poses.push_back(p);
  }
  return poses;
}

std::vector<StampedPose> MapPoses(const std::vector<StampedPose>& in, const Similarity& S) {
  std::vector<StampedPose> out = in;
  for (auto& p : out) p.g = S.Apply(p.g);
  return out;
}

EvaluationOptions WithAlignment(AlignmentMode mode) {
  EvaluationOptions options;
  options.alignment.mode = mode;
  return options;
}

// Noise-free identities hold to rounding: positions are O(5 m), so 1e-9 m (and the angle
// equivalent 1e-6 deg, where acos-free Log keeps ~1e-8 rad) is many orders above double error.

TEST(TrajectoryMetricsTest, TrajectoryAgainstItselfIsZero) {
  const auto truth = Figure8();
  for (AlignmentMode mode :
       {AlignmentMode::kNone, AlignmentMode::kSe3, AlignmentMode::kSim3, AlignmentMode::kPosYaw}) {
    const TrajectoryEvaluation r = EvaluateTrajectory(truth, truth, WithAlignment(mode));
    EXPECT_EQ(r.matched, truth.size());
    EXPECT_LT(r.ate.translation.max, 1e-9) << AlignmentName(mode);
    EXPECT_LT(r.ate.rotation_deg.max, 1e-6);
    EXPECT_LT(r.rpe.translation.max, 1e-9);
    EXPECT_LT(r.rpe.rotation_deg.max, 1e-6);
    EXPECT_NEAR(r.scale_factor, 1.0, 1e-12);
    EXPECT_NEAR(r.sim3_scale, 1.0, 1e-12);
    EXPECT_EQ(r.rpe.pairs.size(), truth.size() - 25);  // 1 s at 25 Hz
  }
}

TEST(TrajectoryMetricsTest, RigidlyMovedCopy) {
  const auto truth = Figure8();
  Similarity move;
  move.R = core::Exp(Vec3(0.2, -0.1, 0.8));
  move.T = Vec3(1.0, -3.0, 2.0);
  const auto moved = MapPoses(truth, move);
  const TrajectoryEvaluation se3 =
      EvaluateTrajectory(truth, moved, WithAlignment(AlignmentMode::kSe3));
  EXPECT_LT(se3.ate.translation.max, 1e-9);
  EXPECT_LT(se3.ate.rotation_deg.max, 1e-6);
  // The RPE does not see a rigid motion of the whole estimate, aligned or not.
  const TrajectoryEvaluation none =
      EvaluateTrajectory(truth, moved, WithAlignment(AlignmentMode::kNone));
  EXPECT_LT(none.rpe.translation.max, 1e-9);
  // Unaligned: every rotation error is the angle of move.R (R_est^T R_ref = R^T move.R^T R).
  EXPECT_NEAR(none.ate.rotation_deg.rmse, std::sqrt(0.69) * kRadToDeg, 1e-9);  // |(0.2, -0.1, 0.8)|
  EXPECT_NEAR(none.ate.rotation_deg.std, 0.0, 1e-6);
  // A pure offset c: every ATE error is |c| unaligned.
  Similarity shift;
  shift.T = Vec3(0.3, 0.4, 1.2);  // |c| = 1.3
  const TrajectoryEvaluation offset =
      EvaluateTrajectory(truth, MapPoses(truth, shift), WithAlignment(AlignmentMode::kNone));
  EXPECT_NEAR(offset.ate.translation.rmse, 1.3, 1e-12);
  EXPECT_NEAR(offset.ate.translation.mean, 1.3, 1e-12);
  EXPECT_NEAR(offset.ate.translation.median, 1.3, 1e-12);
  EXPECT_NEAR(offset.ate.translation.std, 0.0, 1e-9);
  EXPECT_NEAR(offset.scale_factor, 1.0, 1e-12);
}

TEST(TrajectoryMetricsTest, ScaledCopy) {
  const auto truth = Figure8();
  Similarity scaled = {core::Exp(Vec3(0.0, 0.3, -1.0)), Vec3(5.0, 0.0, -1.0), 2.5};
  const auto estimate = MapPoses(truth, scaled);
  const TrajectoryEvaluation sim3 =
      EvaluateTrajectory(truth, estimate, WithAlignment(AlignmentMode::kSim3));
  // Estimate = 2.5 x truth, so the Sim(3) scale mapping it back is 1 / 2.5, and rho is 2.5.
  EXPECT_NEAR(sim3.sim3_scale, 1.0 / 2.5, 1e-12);
  EXPECT_NEAR(sim3.alignment.scale, 1.0 / 2.5, 1e-12);
  EXPECT_NEAR(sim3.scale_factor, 2.5, 1e-12);
  EXPECT_LT(sim3.ate.translation.max, 1e-9);
  EXPECT_LT(sim3.rpe.translation.max, 1e-9);  // aligned before the RPE, as evo_rpe -as
  const TrajectoryEvaluation se3 =
      EvaluateTrajectory(truth, estimate, WithAlignment(AlignmentMode::kSe3));
  EXPECT_GT(se3.ate.translation.rmse, 1.0);
}

TEST(TrajectoryMetricsTest, YawRotatedCopy) {
  const auto truth = Figure8();
  Similarity yaw;
  yaw.R = core::Exp(Vec3(0.0, 0.0, 2.0));
  yaw.T = Vec3(-1.0, 7.0, 0.25);
  const TrajectoryEvaluation r =
      EvaluateTrajectory(truth, MapPoses(truth, yaw), WithAlignment(AlignmentMode::kPosYaw));
  EXPECT_LT(r.ate.translation.max, 1e-9);
  EXPECT_LT(r.ate.rotation_deg.max, 1e-6);
}

TEST(TrajectoryMetricsTest, GaussianPositionNoiseHasTheExpectedRmse) {
  // T_hat = T + n, n ~ N(0, sigma^2 I3), no alignment: e = |n| has E[e^2] = 3 sigma^2 and
  // Var[e^2] = 6 sigma^4 (sigma^2 times a chi-square(3)), and E[e] = 2 sqrt(2/pi) sigma (chi(3)
  // mean) with Var[e] = 3 sigma^2 - E[e]^2. The tolerances are 4 standard errors of the mean of
  // n = 5000 frames: a fixed seed passes or fails deterministically, and a right formula lands
  // within 4 SE with probability 0.99994.
  const double sigma = 0.05;
  const auto truth = Figure8(250.0, 20.0);
  auto estimate = truth;
  core::RandomStream rng(2024, "ate-noise");
  for (auto& p : estimate) p.g.T += sigma * Vec3(rng.Normal(), rng.Normal(), rng.Normal());
  const TrajectoryEvaluation r =
      EvaluateTrajectory(truth, estimate, WithAlignment(AlignmentMode::kNone));
  const double n = static_cast<double>(truth.size());
  const double ms = r.ate.translation.rmse * r.ate.translation.rmse;
  EXPECT_NEAR(ms, 3.0 * sigma * sigma, 4.0 * std::sqrt(6.0) * sigma * sigma / std::sqrt(n));
  const double mean = 2.0 * std::sqrt(2.0 / M_PI) * sigma;
  EXPECT_NEAR(r.ate.translation.mean, mean,
              4.0 * std::sqrt(3.0 * sigma * sigma - mean * mean) / std::sqrt(n));
  // Aligned, the fit absorbs 6 of 3n degrees of freedom: E[rmse^2] = 3 sigma^2 (1 - 2/n).
  const TrajectoryEvaluation se3 =
      EvaluateTrajectory(truth, estimate, WithAlignment(AlignmentMode::kSe3));
  EXPECT_LE(se3.ate.translation.rmse, r.ate.translation.rmse);
  EXPECT_NEAR(se3.ate.translation.rmse * se3.ate.translation.rmse, 3.0 * sigma * sigma,
              4.0 * std::sqrt(6.0) * sigma * sigma / std::sqrt(n));
}

TEST(TrajectoryMetricsTest, RpeOfAScaleDrift) {
  // Reference moves 1 m per frame along x, the estimate 1.1 m: every relative pose over d frames
  // is off by 0.1 d m along x, and there is no rotation error.
  std::vector<StampedPose> truth, estimate;
  for (int k = 0; k < 50; ++k) {
    StampedPose q;
    q.t_s = 0.04 * k;
    q.g.T = Vec3(k, 0.0, 0.0);
    truth.push_back(q);
    q.g.T = Vec3(1.1 * k, 0.0, 0.0);
    estimate.push_back(q);
  }
  EvaluationOptions options = WithAlignment(AlignmentMode::kNone);
  options.rpe.unit = DeltaUnit::kFrames;
  options.rpe.delta = 2;
  TrajectoryEvaluation r = EvaluateTrajectory(truth, estimate, options);
  EXPECT_EQ(r.rpe.pairs.size(), 48u);
  EXPECT_NEAR(r.rpe.translation.rmse, 0.2, 1e-12);
  EXPECT_NEAR(r.rpe.translation.max, 0.2, 1e-12);
  EXPECT_NEAR(r.rpe.rotation_deg.max, 0.0, 1e-12);
  // 3.3 m of estimate path is 3 frames; on the reference path it would be 3.3 frames -> 3.
  options.rpe.unit = DeltaUnit::kMeters;
  options.rpe.delta = 3.3;
  r = EvaluateTrajectory(truth, estimate, options);
  ASSERT_FALSE(r.rpe.pairs.empty());
  for (const auto& [i, j] : r.rpe.pairs) EXPECT_EQ(j, i + 3);
  EXPECT_EQ(r.rpe.pairs.size(), 47u);
  EXPECT_NEAR(r.rpe.translation.mean, 0.3, 1e-12);
  // 1 s at 25 Hz is 25 frames.
  options.rpe.unit = DeltaUnit::kSeconds;
  options.rpe.delta = 1.0;
  r = EvaluateTrajectory(truth, estimate, options);
  ASSERT_EQ(r.rpe.pairs.size(), 25u);
  for (const auto& [i, j] : r.rpe.pairs) EXPECT_EQ(j, i + 25);
  EXPECT_NEAR(r.rpe.translation.rmse, 2.5, 1e-12);
}

TEST(TrajectoryMetricsTest, RpeOfAYawRateDrift) {
  // The estimate turns w rad per frame more than the reference: the rotation error over d frames
  // is w d, whatever i.
  const double w = 0.01;
  std::vector<StampedPose> truth, estimate;
  for (int k = 0; k < 40; ++k) {
    StampedPose q;
    q.t_s = 0.1 * k;
    q.g.T = Vec3(k, 0.0, 0.0);
    truth.push_back(q);
    q.g.R = core::Exp(Vec3(0.0, 0.0, w * k));
    estimate.push_back(q);
  }
  EvaluationOptions options = WithAlignment(AlignmentMode::kNone);
  options.rpe.unit = DeltaUnit::kFrames;
  options.rpe.delta = 5;
  const TrajectoryEvaluation r = EvaluateTrajectory(truth, estimate, options);
  EXPECT_NEAR(r.rpe.rotation_deg.rmse, 5 * w * kRadToDeg, 1e-9);
  EXPECT_NEAR(r.rpe.rotation_deg.std, 0.0, 1e-9);
}

TEST(TrajectoryMetricsTest, ScaleFactorSkipsFramesNearTheCentroid) {
  // Reference positions at -1, 0.05, 0.95 (mean 0): the middle one is within 0.1 m and skipped.
  const std::vector<Pose> reference = {{Mat3::Identity(), Vec3(-1.0, 0, 0)},
                                       {Mat3::Identity(), Vec3(0.05, 0, 0)},
                                       {Mat3::Identity(), Vec3(0.95, 0, 0)}};
  std::vector<Pose> estimate = reference;
  estimate[0].T *= 2.0;  // ratio 2
  estimate[1].T *= 7.0;  // skipped
  estimate[2].T *= 2.0;  // 1.9; the estimate's mean moves to (-2 + 0.35 + 1.9) / 3
  size_t used = 0;
  const double rho = ScaleFactor(reference, estimate, 0.1, &used);
  EXPECT_EQ(used, 2u);
  const double mean_est = (-2.0 + 0.35 + 1.9) / 3.0;
  EXPECT_NEAR(rho, 0.5 * (std::abs(-2.0 - mean_est) / 1.0 + std::abs(1.9 - mean_est) / 0.95),
              1e-12);
  EXPECT_TRUE(std::isnan(ScaleFactor(reference, estimate, 5.0)));
}

TEST(TrajectoryMetricsTest, DifferentRatesAreAssociated) {
  // Reference at 200 Hz, estimate at 25 Hz and 1 ms late: every estimate pose is matched once.
  const auto truth = Figure8(200.0, 10.0);
  std::vector<StampedPose> estimate;
  for (size_t k = 0; k < truth.size(); k += 8) {
    StampedPose p = truth[k];
    p.t_s += 0.001;
    estimate.push_back(p);
  }
  const TrajectoryEvaluation r = EvaluateTrajectory(truth, estimate);
  EXPECT_EQ(r.matched, estimate.size());
  EXPECT_LT(r.ate.translation.max, 1e-9);
}

TEST(TrajectoryMetricsTest, BadInputThrows) {
  const auto truth = Figure8();
  auto late = truth;
  for (auto& p : late) p.t_s += 100.0;
  EXPECT_THROW(EvaluateTrajectory(truth, late), core::InvalidInput);
  std::vector<StampedPose> line;
  for (int k = 0; k < 10; ++k) line.push_back({0.1 * k, {Mat3::Identity(), Vec3(k, 0, 0)}});
  EXPECT_THROW(EvaluateTrajectory(line, line), core::InvalidInput);  // se3 on a line
  EvaluationOptions bad;
  bad.rpe.delta = 1.5;
  bad.rpe.unit = DeltaUnit::kFrames;
  EXPECT_THROW(EvaluateTrajectory(truth, truth, bad), core::InvalidInput);
  // A delta longer than the trajectory gives no pairs, not an error, in the library.
  EvaluationOptions long_delta;
  long_delta.rpe.delta = 1000.0;
  const TrajectoryEvaluation r = EvaluateTrajectory(truth, truth, long_delta);
  EXPECT_TRUE(r.rpe.pairs.empty());
  EXPECT_TRUE(std::isnan(r.rpe.translation.rmse));
}

/// Poses on the x axis at the given positions (identity rotations), one per second.
std::vector<Pose> OnTheXAxis(const std::vector<double>& x) {
  std::vector<Pose> poses(x.size());
  for (size_t k = 0; k < x.size(); ++k) poses[k].T = Vec3(x[k], 0.0, 0.0);
  return poses;
}

TEST(TrajectoryMetricsTest, RpePathLengthIsMeasuredOnTheTrajectoryItIsAskedFor) {
  // The reference moves 0.5 m per frame, the unaligned estimate 1 m, the aligned estimate (what
  // ComputeRpe is given, here the estimate scaled by 2) 2 m. With d = 2 m the pairs are (i, i + 1)
  // measured on the aligned estimate (the default, as evo) and (i, i + 4) on the reference.
  // Rules out: measuring on the reference by default or on the estimate with
  // pairs_from_reference (the flag ignored or inverted), and measuring on the unaligned
  // estimate (matched.estimate, pairs (i, i + 2)).
  MatchedTrajectories matched;
  std::vector<double> ref_x, est_x, aligned_x;
  for (int k = 0; k < 12; ++k) {
    matched.t_s.push_back(k);
    ref_x.push_back(0.5 * k);
    est_x.push_back(1.0 * k);
    aligned_x.push_back(2.0 * k);
  }
  matched.reference = OnTheXAxis(ref_x);
  matched.estimate = OnTheXAxis(est_x);
  const std::vector<Pose> aligned = OnTheXAxis(aligned_x);
  RpeOptions options;
  options.unit = DeltaUnit::kMeters;
  options.delta = 2.0;
  for (bool from_reference : {false, true}) {
    options.pairs_from_reference = from_reference;
    const size_t step = from_reference ? 4 : 1;
    std::vector<std::pair<size_t, size_t>> expected;
    for (size_t i = 0; i + step < 12; ++i) expected.emplace_back(i, i + step);
    EXPECT_EQ(ComputeRpe(matched, aligned, options).pairs, expected)
        << "pairs_from_reference " << from_reference;
  }
}

TEST(TrajectoryMetricsTest, RpeTiesOnRepeatedPosesPickTheFirstIndex) {
  // Positions 0, 1, 1, 1, 2, 3, 3 m (the body stands still at frames 1..3 and 5..6), d = 1 m:
  // L(0, j) = 0, 1, 1, 1, 2, 3, 3 ties at j = 1, 2, 3; evo's search refines to the left when the
  // left neighbour is as good, so the pair is the first index reaching the length: (0, 1). From
  // 1, 2 or 3 the length first reaches 1 m at j = 4; from 4 at j = 5; from 5 and 6 the path never
  // grows, so they have no pair.
  // Rules out: a strict comparison with the left neighbour (picks (0, 2), the middle of the
  // tie) and moving right on ties (<= with the right neighbour: loses the pair of frame 0).
  const std::vector<Pose> poses = OnTheXAxis({0, 1, 1, 1, 2, 3, 3});
  const std::vector<double> t_s = {0, 1, 2, 3, 4, 5, 6};
  RpeOptions options;
  options.unit = DeltaUnit::kMeters;
  options.delta = 1.0;
  const std::vector<std::pair<size_t, size_t>> expected = {{0, 1}, {1, 4}, {2, 4}, {3, 4}, {4, 5}};
  EXPECT_EQ(RpePairs(t_s, poses, options), expected);
}

TEST(TrajectoryMetricsTest, SpacedPairsByFramesAreConsecutiveMultiplesOfDelta) {
  // evo without --all_pairs, -d 3 -u f: ids 0, 3, 6, 9 (< n = 11), pairs between consecutive ids.
  const std::vector<Pose> poses = OnTheXAxis({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  const std::vector<double> t_s(poses.size(), 0.0);
  RpeOptions options;
  options.unit = DeltaUnit::kFrames;
  options.delta = 3.0;
  options.pairs = PairSelection::kSpaced;
  const std::vector<std::pair<size_t, size_t>> expected = {{0, 3}, {3, 6}, {6, 9}};
  EXPECT_EQ(RpePairs(t_s, poses, options), expected);
  options.pairs = PairSelection::kAll;
  EXPECT_EQ(RpePairs(t_s, poses, options).size(), 8u);  // (0, 3) .. (7, 10)
}

TEST(TrajectoryMetricsTest, SpacedPairsByPathAccumulateAndReset) {
  // Positions 0, 0.5, 0.25, 0.75, 1, 2.25, 2.5, 3.5 m (binary fractions: the sums are exact),
  // d = 1 m. Walking: s = 0.5, 0.75, 1.25 -> id 3, reset; 0.25, 1.5 -> id 5, reset; 0.25,
  // 1.25 -> id 7. Pairs (3, 5), (5, 7).
  // Rules out: appending index 0 first (adds (0, 3)); carrying s - d over instead of resetting
  // (s = 0.75 after id 5, so 6 becomes an id); the straight distance from the last id instead of
  // the path (first id 4, where |x| reaches 1, not 3).
  const std::vector<Pose> poses = OnTheXAxis({0, 0.5, 0.25, 0.75, 1, 2.25, 2.5, 3.5});
  const std::vector<double> t_s = {0, 1, 2, 3, 4, 5, 6, 7};
  RpeOptions options;
  options.unit = DeltaUnit::kMeters;
  options.delta = 1.0;
  options.pairs = PairSelection::kSpaced;
  const std::vector<std::pair<size_t, size_t>> expected = {{3, 5}, {5, 7}};
  EXPECT_EQ(RpePairs(t_s, poses, options), expected);
}

TEST(TrajectoryMetricsTest, SpacedPairsBySecondsStartAtZero) {
  // t = 0, 0.3, 0.55, 1, 1.4, 2.05, 2.1, 3 s, d = 1 s, tolerance 0.1: the spacings' median is
  // 0.4 s, so c = min(0.1, 0.2) = 0.1 and an id follows the last one at >= 0.9 s: ids 0, 3
  // (1 s), 5 (1.05 s), 7 (0.95 s).
  const std::vector<double> t_s = {0, 0.3, 0.55, 1, 1.4, 2.05, 2.1, 3};
  const std::vector<Pose> poses = OnTheXAxis({0, 1, 2, 3, 4, 5, 6, 7});
  RpeOptions options;
  options.unit = DeltaUnit::kSeconds;
  options.delta = 1.0;
  options.pairs = PairSelection::kSpaced;
  const std::vector<std::pair<size_t, size_t>> expected = {{0, 3}, {3, 5}, {5, 7}};
  EXPECT_EQ(RpePairs(t_s, poses, options), expected);
  // On a uniform 25 Hz rate, 1 s spaced equals 25 frames spaced.
  std::vector<double> uniform(101);
  for (size_t k = 0; k < uniform.size(); ++k) uniform[k] = 0.04 * static_cast<double>(k);
  std::vector<double> x(uniform.size(), 0.0);
  const std::vector<Pose> still = OnTheXAxis(x);
  RpeOptions frames = options;
  frames.unit = DeltaUnit::kFrames;
  frames.delta = 25.0;
  const std::vector<std::pair<size_t, size_t>> every_25 = {{0, 25}, {25, 50}, {50, 75}, {75, 100}};
  EXPECT_EQ(RpePairs(uniform, still, options), every_25);
  EXPECT_EQ(RpePairs(uniform, still, frames), every_25);
}

}  // namespace
}  // namespace viomc::evaluation
