/// The contract of estimators/estimator.h, checked for every name of EstimatorNames(): a new
/// back-end gets these tests by being in the factory's list. Noise-free inputs follow the truth;
/// gross corruption gives finite estimates or a recorded divergence; the same trial gives the
/// same bits on any thread; frames out of order are ignored; Latest() before any frame is the
/// prior.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <functional>
#include <thread>

#include "core/so3.h"
#include "core/time.h"
#include "estimators/estimator.h"
#include "estimators/estimator_options.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"

namespace viomc::estimators {
namespace {

/// The default world cut to `duration_s` (the same trajectory start, points and tracker).
simulation::World WorldOf(double duration_s) {
  simulation::WorldOptions o;
  o.trajectory.duration_s = duration_s;
  return simulation::MakeWorld(o);
}

/// 3 s, 76 frames: long enough for landmarks to enter and windows to fill, short enough for
/// the sanitizer run.
const simulation::World& ShortWorld() {
  static const simulation::World world = WorldOf(3.0);
  return world;
}

/// 20 s, 501 frames: corruption has time to push an estimator off.
const simulation::World& CorruptionWorld() {
  static const simulation::World world = WorldOf(20.0);
  return world;
}

/// A trial of `world` whose estimator is told the default IMU densities and `assumed_sigma_px`,
/// started from the trial's draw of the prior (or at the truth).
experiments::TrialRecord RunOn(
    const std::string& name, const simulation::World& world,
    const simulation::TrialOptions& trial_options, uint64_t seed, double assumed_sigma_px,
    experiments::StartState start = experiments::StartState::kPriorDraw) {
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, {seed, 0, 0});
  experiments::RunOptions run;
  run.start_state = start;
  return experiments::RunTrial(
      world, trial, name,
      experiments::SensorsFor(world.options, simulation::TrialOptions{}, assumed_sigma_px),
      EstimatorOptions{}, run);
}

template <typename Matrix>
bool SameBits(const Matrix& a, const Matrix& b) {
  return std::memcmp(a.data(), b.data(), sizeof(a(0)) * a.size()) == 0;
}

/// Bit for bit: NaN equals NaN, 0.0 differs from -0.0.
bool SameBits(const core::NavEstimate& a, const core::NavEstimate& b) {
  return a.x.t_ns == b.x.t_ns && SameBits(a.x.R_sb, b.x.R_sb) && SameBits(a.x.T_sb, b.x.T_sb) &&
         SameBits(a.x.V_sb, b.x.V_sb) && SameBits(a.x.b_g, b.x.b_g) && SameBits(a.x.b_a, b.x.b_a) &&
         SameBits(a.P, b.P);
}

bool Finite(const core::NavEstimate& e) {
  return e.x.R_sb.allFinite() && e.x.T_sb.allFinite() && e.x.V_sb.allFinite() &&
         e.x.b_g.allFinite() && e.x.b_a.allFinite() && e.P.allFinite();
}

/// Feeds the first `frames` frames of `trial` to `e` as experiments::RunTrial does (a frame right
/// after the IMU sample at its time; frames are on the IMU grid), calls `after_sample(k)` after
/// sample k and its frames, and returns Latest() after each frame.
std::vector<core::NavEstimate> Drive(Estimator* e, const simulation::TrialData& trial,
                                     size_t frames,
                                     const std::function<void(size_t)>& after_sample) {
  std::vector<core::NavEstimate> latest;
  size_t next = 0;
  const std::vector<core::ImuSample>& samples = trial.imu.samples;
  for (size_t k = 0; k < samples.size() && next < frames; ++k) {
    e->AddImu(samples[k]);
    for (; next < frames && trial.frames[next].t_ns == samples[k].t_ns; ++next) {
      e->AddFrame(trial.frames[next]);
      latest.push_back(e->Latest());
    }
    after_sample(k);
  }
  return latest;
}

// Noise-free IMU samples, exact pixels and a start at the truth: every measurement agrees with
// the true trajectory, so the truth is where a correct estimator stays, and only rounding moves
// it. A relative rounding error eps = 2.2e-16 made at each of the N = 1200 IMU steps of the 3 s
// gives at most N eps = 3e-13 rad of attitude, which tilts gravity into up to
// 3e-13 * 9.81 m/s^2 * (3 s)^2 / 2 = 1.3e-11 m, plus N eps (|T| + |V| t) = 1200 eps (6 m +
// 5 m/s * 3 s) = 6e-12 m of position and velocity rounding: ~2e-11 m in all. Measured (Release,
// GCC 12): 1.9e-14 m and 1e-15 rad for both estimators; the EKF gives 4e-12 m over 80 s. The
// tolerance, 1e-9 m and 1e-9 rad, leaves a factor 50 over the bound for the conditioning of the
// filter's and the solver's linear algebra, and is far below what a modelling error gives
// (gravity wrong by 1 part in 1e6 alone: 9.81e-6 m/s^2 * (3 s)^2 / 2 = 4.4e-5 m).
constexpr double kNoiseFreeTolerance = 1e-9;  ///< m and rad

class EstimatorContract : public ::testing::TestWithParam<std::string> {};

TEST_P(EstimatorContract, NoiseFreeInputsFollowTheTruth) {
  simulation::TrialOptions o;
  o.imu = {0.0, 0.0, 0.0, 0.0};
  // From the truth: a draw of the prior would leave its (unobservable) position and yaw error.
  const experiments::TrialRecord r =
      RunOn(GetParam(), ShortWorld(), o, 0, 1.0, experiments::StartState::kTruth);
  ASSERT_FALSE(r.diverged);
  ASSERT_EQ(r.estimates.size(), ShortWorld().frames.size());
  double position = 0.0, angle = 0.0;
  for (size_t i = 0; i < r.estimates.size(); ++i) {
    const core::NavState& x = r.estimates[i].x;
    ASSERT_EQ(x.t_ns, r.truth[i].t_ns) << "frame " << i;
    position = std::max(position, (x.T_sb - r.truth[i].T_sb).norm());
    angle = std::max(angle, core::RotationAngle(r.truth[i].R_sb.transpose() * x.R_sb));
  }
  std::printf("%s noise-free: max position error %.3g m, max angle error %.3g rad over 3 s\n",
              GetParam().c_str(), position, angle);
  EXPECT_LT(position, kNoiseFreeTolerance);
  EXPECT_LT(angle, kNoiseFreeTolerance);
}

TEST_P(EstimatorContract, GrossCorruptionGivesFiniteEstimatesOrARecordedDivergence) {
  // Every estimate is finite, except the last one of a trial stopped by a recorded divergence;
  // a trial that was not stopped has every frame.
  struct Case {
    const char* name;
    simulation::CorruptionOptions corruption;
    double assumed_sigma_px;
  };
  for (const Case& c : {Case{"attribution 40 %", {0.0, 0.0, 0.4}, 0.5},
                        Case{"pixel noise 30 px, assumed 0.5", {30.0, 0.0, 0.0}, 0.5},
                        Case{"pixel noise 1 px, assumed 100", {1.0, 0.0, 0.0}, 100.0},
                        Case{"drift 0.5 px/frame", {0.0, 0.5, 0.0}, 0.5}}) {
    simulation::TrialOptions o;
    o.corruption = c.corruption;
    const experiments::TrialRecord r =
        RunOn(GetParam(), CorruptionWorld(), o, 3, c.assumed_sigma_px);
    std::printf("%s, %s: %zu frames, %s\n", GetParam().c_str(), c.name, r.estimates.size(),
                r.diverged ? "diverged" : "kept going");
    ASSERT_FALSE(r.estimates.empty()) << c.name;
    if (!r.diverged) {
      EXPECT_EQ(r.estimates.size(), CorruptionWorld().frames.size()) << c.name;
    }
    const size_t healthy = r.estimates.size() - (r.diverged ? 1 : 0);
    for (size_t i = 0; i < healthy; ++i) {
      ASSERT_TRUE(Finite(r.estimates[i])) << c.name << ", frame " << i;
    }
  }
}

TEST_P(EstimatorContract, ATrialGivesTheSameBitsOnAnyThread) {
  // Alone on this thread, then on two threads at once (each thread allocates from its own heap
  // arena, so every buffer sits elsewhere).
  simulation::TrialOptions o;
  o.corruption.sigma_px = 1.0;
  auto run = [&] { return RunOn(GetParam(), ShortWorld(), o, 4, 1.0); };
  const experiments::TrialRecord alone = run();
  experiments::TrialRecord a, b;
  std::thread ta([&] { a = run(); });
  std::thread tb([&] { b = run(); });
  ta.join();
  tb.join();
  ASSERT_FALSE(alone.diverged);
  for (const experiments::TrialRecord* r : {&a, &b}) {
    ASSERT_EQ(r->estimates.size(), alone.estimates.size());
    for (size_t i = 0; i < alone.estimates.size(); ++i) {
      ASSERT_TRUE(SameBits(r->estimates[i], alone.estimates[i])) << "frame " << i;
    }
    EXPECT_EQ(r->stats.gating_rejections, alone.stats.gating_rejections);
    EXPECT_EQ(r->stats.features_initialized, alone.stats.features_initialized);
    EXPECT_EQ(r->stats.solver_iterations, alone.stats.solver_iterations);
  }
}

TEST_P(EstimatorContract, FramesOutOfOrderAreIgnored) {
  // Halfway between frames 20 and 21, three frames out of order: frame 19 again (before the
  // previous frame), frame 20 again (not after it), and frame 21 stamped a quarter period
  // after frame 20 (after the previous frame, before the last IMU sample). Each leaves Latest() and
  // the frame count as they were, and the run goes on exactly as without them.
  const simulation::World& world = ShortWorld();
  simulation::TrialOptions o;
  o.corruption.sigma_px = 1.0;
  const simulation::TrialData trial = simulation::MakeTrial(world, o, {5, 0, 0});
  const std::vector<core::NavState> truth = simulation::GroundTruth(world, trial.imu);
  const SensorModel sensors = experiments::SensorsFor(world.options, o, 1.0);
  constexpr size_t kFrames = 40, kPrevious = 20;
  const int64_t period_ns = trial.frames[1].t_ns - trial.frames[0].t_ns;
  const size_t inject_at = (trial.frames[kPrevious].t_ns + period_ns / 2) / core::kImuPeriodNs;

  auto clean = MakeEstimator(GetParam(), sensors, EstimatorOptions{});
  clean->Initialize(truth[0], experiments::RunOptions{}.Prior());
  const std::vector<core::NavEstimate> expected = Drive(clean.get(), trial, kFrames, [](size_t) {});

  auto e = MakeEstimator(GetParam(), sensors, EstimatorOptions{});
  e->Initialize(truth[0], experiments::RunOptions{}.Prior());
  core::FeatureFrame early = trial.frames[kPrevious + 1];
  early.t_ns = trial.frames[kPrevious].t_ns + period_ns / 4;
  int injected = 0;
  const std::vector<core::NavEstimate> got = Drive(e.get(), trial, kFrames, [&](size_t k) {
    if (k != inject_at) return;
    ASSERT_LT(early.t_ns, trial.imu.samples[k].t_ns);
    const core::FeatureFrame* out_of_order[] = {&trial.frames[kPrevious - 1],
                                                &trial.frames[kPrevious], &early};
    for (const core::FeatureFrame* f : out_of_order) {
      const core::NavEstimate before = e->Latest();
      const int64_t frames = e->Stats().frames;
      e->AddFrame(*f);
      EXPECT_TRUE(SameBits(e->Latest(), before)) << "frame at " << f->t_ns << " ns";
      EXPECT_EQ(e->Stats().frames, frames) << "frame at " << f->t_ns << " ns";
      ++injected;
    }
  });
  EXPECT_EQ(injected, 3);
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(SameBits(got[i], expected[i])) << "frame " << i;
  }
}

TEST_P(EstimatorContract, LatestBeforeAnyFrameIsThePrior) {
  // A full (not diagonal) prior, so that every entry of P0 is seen to come back.
  const simulation::World& world = ShortWorld();
  simulation::TrialOptions o;
  o.imu = {0.0, 0.0, 0.0, 0.0};
  const simulation::TrialData trial = simulation::MakeTrial(world, o, {6, 0, 0});
  const std::vector<core::NavState> truth = simulation::GroundTruth(world, trial.imu);
  core::NavCovariance A;
  for (int i = 0; i < core::kNavDim; ++i) {
    for (int j = 0; j < core::kNavDim; ++j) A(i, j) = 1e-3 * std::sin(1.0 + i + 3.0 * j);
  }
  const core::NavCovariance P0 = A * A.transpose() + 1e-6 * core::NavCovariance::Identity();
  core::NavEstimate prior;
  prior.x = truth[0];
  prior.P = P0;

  auto e =
      MakeEstimator(GetParam(), experiments::SensorsFor(world.options, o, 1.0), EstimatorOptions{});
  e->Initialize(prior.x, prior.P);
  EXPECT_TRUE(SameBits(e->Latest(), prior));
  EXPECT_EQ(e->Stats().frames, 0);

  // The IMU samples up to the one of frame 1, without a frame: the prior as it was, or the
  // prior propagated to the last sample (noise-free samples: onto the truth there).
  const size_t last = trial.frames[1].t_ns / core::kImuPeriodNs;
  for (size_t k = 0; k <= last; ++k) e->AddImu(trial.imu.samples[k]);
  const core::NavEstimate after = e->Latest();
  if (after.x.t_ns == prior.x.t_ns) {
    EXPECT_TRUE(SameBits(after, prior));
  } else {
    ASSERT_EQ(after.x.t_ns, trial.imu.samples[last].t_ns);
    ASSERT_TRUE(Finite(after));
    EXPECT_LT((after.x.T_sb - truth[last].T_sb).norm(), kNoiseFreeTolerance);
  }
  EXPECT_EQ(e->Stats().frames, 0);
}

/// "ekf" -> "ekf"; any character a test name cannot hold becomes '_'.
std::string TestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(, EstimatorContract, ::testing::ValuesIn(EstimatorNames()), TestName);

}  // namespace
}  // namespace viomc::estimators
