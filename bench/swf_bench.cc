/// The smoother's hot paths in viomc_bench (main() is in viomc_bench.cc):
///
///   BM_Preintegrate         one IMU sample into an ImuPreintegration (deltas, covariance and
///                           bias Jacobians), over the samples of one 40 ms frame interval
///   BM_SwfWindowSolve/K     one window solve (Ceres, as in every frame) of a window of K states
///                           from the default world at sigma_px = 1: the window of the first
///                           40 s with the most residual blocks, solved again from the values
///                           its frame's solve started from
///   BM_SwfTrial/K           a whole 80 s trial of the default world at sigma_px = 1, window K
///                           (the default smoother: docs/swf.md, "Session 12")
///   BM_SwfDesign/NAME       the same trial (window 10) for the fixed-lag smoother before it
///                           (odometry: SwfOptions::FixedLagOdometry) and that with landmarks
///                           in the prior alone (lip), so that each design's CPU sits next to its
///                           ATE in docs/swf.md
///
/// Counters: solver_iterations (solver iterations per solve, or per frame for a trial), states,
/// landmarks and residual_blocks of the window (after the frame).
#include <benchmark/benchmark.h>

#include <limits>
#include <map>
#include <memory>

#include "bench/bench_world.h"
#include "core/time.h"
#include "estimators/estimator_options.h"
#include "estimators/factors/imu_preintegration.h"
#include "estimators/swf/swf.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"

namespace viomc {
namespace {

using bench::DefaultTrial;
using bench::DefaultWorld;
using bench::OnePixel;
using bench::Sensors;

void BM_Preintegrate(benchmark::State& state) {
  const simulation::TrialData& trial = DefaultTrial();
  // The steps of the 16 samples of one frame interval, as the smoother integrates them.
  const std::vector<estimators::factors::ImuStep> steps =
      estimators::factors::StepsBetween(trial.imu.samples, 0, core::kFramePeriodNs);
  const estimators::SensorModel sensors = Sensors();
  for (auto _ : state) {
    estimators::factors::ImuPreintegration p(core::Vec3::Zero(), core::Vec3::Zero(), sensors.imu);
    p.Integrate(steps);
    benchmark::DoNotOptimize(p.covariance().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(steps.size()));
  state.counters["samples"] = static_cast<double>(steps.size());
}
BENCHMARK(BM_Preintegrate);

/// Feeds the default trial to `swf` up to frame `last` (inclusive) or 40 s, whichever is first.
void Feed(estimators::swf::Swf* swf, size_t last) {
  const simulation::TrialData& trial = DefaultTrial();
  swf->Initialize(simulation::GroundTruth(DefaultWorld(), trial.imu)[0],
                  experiments::RunOptions{}.Prior());
  const int64_t end_ns = 40'000'000'000;
  size_t frame = 0;
  for (size_t k = 0; k < trial.imu.samples.size() && trial.imu.samples[k].t_ns <= end_ns; ++k) {
    swf->AddImu(trial.imu.samples[k]);
    while (frame <= last && frame < trial.frames.size() &&
           trial.frames[frame].t_ns <= trial.imu.samples[k].t_ns) {
      swf->AddFrame(trial.frames[frame++]);
    }
  }
}

/// A smoother with window K at the frame of the first 40 s of the default trial whose window
/// has the most residual blocks (found by a first run; a second run stops there), ready for
/// SolveLastWindowAgain.
estimators::swf::Swf& WindowFor(int window_size) {
  static std::map<int, std::unique_ptr<estimators::swf::Swf>> smoothers;
  auto it = smoothers.find(window_size);
  if (it != smoothers.end()) return *it->second;
  estimators::swf::SwfOptions options;
  options.window_size = window_size;
  size_t best = 0;
  {
    estimators::swf::Swf scout(Sensors(), options);
    Feed(&scout, std::numeric_limits<size_t>::max());
    const auto& log = scout.Stats().solver_log;
    for (size_t i = 0; i < log.size(); ++i) {
      if (log[i].residual_blocks > log[best].residual_blocks) best = i;
    }
  }
  auto swf = std::make_unique<estimators::swf::Swf>(Sensors(), options);
  Feed(swf.get(), best);
  return *smoothers.emplace(window_size, std::move(swf)).first->second;
}

void BM_SwfWindowSolve(benchmark::State& state) {
  estimators::swf::Swf& swf = WindowFor(static_cast<int>(state.range(0)));
  int iterations = 0;
  for (auto _ : state) iterations = swf.SolveLastWindowAgain();
  state.counters["solver_iterations"] = iterations;
  state.counters["states"] = swf.WindowStates();
  state.counters["landmarks"] = swf.WindowLandmarks();
  state.counters["residual_blocks"] = swf.Stats().solver_log.back().residual_blocks;
}
BENCHMARK(BM_SwfWindowSolve)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

/// Runs the default 80 s trial with `options` for every iteration and sets the counters.
void RunSwfTrials(benchmark::State& state, const estimators::EstimatorOptions& options) {
  experiments::TrialRecord r;
  for (auto _ : state) {
    r = experiments::RunTrial(DefaultWorld(), DefaultTrial(), "swf", Sensors(), options,
                              experiments::RunOptions{});
    benchmark::DoNotOptimize(r.estimates.data());
  }
  const double frames = static_cast<double>(std::max<int64_t>(1, r.stats.frames));
  double blocks = 0;
  for (const estimators::SolverFrameLog& log : r.stats.solver_log) blocks += log.residual_blocks;
  state.counters["frames"] = frames;
  state.counters["solver_iterations"] = static_cast<double>(r.stats.solver_iterations) / frames;
  state.counters["landmarks"] = r.stats.FeaturesInStateMean();
  state.counters["residual_blocks"] = blocks / frames;
}

void BM_SwfTrial(benchmark::State& state) {
  estimators::EstimatorOptions options;
  options.swf.window_size = static_cast<int>(state.range(0));
  RunSwfTrials(state, options);
}
BENCHMARK(BM_SwfTrial)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SwfDesign(benchmark::State& state, const estimators::swf::SwfOptions& swf) {
  estimators::EstimatorOptions options;
  options.swf = swf;
  RunSwfTrials(state, options);
}

/// The fixed-lag smoother before issue 16's design became the default
/// (SwfOptions::FixedLagOdometry), and it with landmarks in the prior alone.
estimators::swf::SwfOptions Design(bool landmarks_in_prior) {
  estimators::swf::SwfOptions o = estimators::swf::SwfOptions::FixedLagOdometry();
  o.landmarks_in_prior = landmarks_in_prior;
  return o;
}
BENCHMARK_CAPTURE(BM_SwfDesign, odometry, Design(false))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_SwfDesign, lip, Design(true))->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace viomc
