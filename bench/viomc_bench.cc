/// viomc_bench: the hot paths of a sweep, each measured alone, next to the floor of the EKF update.
///
///   BM_EkfPropagate        one IMU sample through Ekf::AddImu (nominal, transition, P_II)
///   BM_EkfUpdate/N         one frame's update with N in-state features (UpdateWithFrame)
///   BM_EkfUpdateFloor/N    the dense covariance work any EKF of that size does per frame,
///                          P - K S K^T in plain Eigen with the same n and m = 2N
///   BM_EkfTrial/N          a whole 80 s trial of the default world at sigma_px = 1, with at most
///                          N features in the state (60 is the default)
///   BM_MakeWorld, BM_MakeTrial, BM_TrialMetrics   simulation and evaluation per trial
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <map>

#include "bench/bench_world.h"
#include "core/allocator.h"
#include "estimators/ekf/ekf.h"
#include "estimators/ekf/ekf_updater.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"

namespace viomc {
namespace {

using bench::DefaultTrial;
using bench::DefaultWorld;
using bench::OnePixel;
using bench::Sensors;

void BM_EkfPropagate(benchmark::State& state) {
  const simulation::TrialData& trial = DefaultTrial();
  estimators::ekf::Ekf ekf(Sensors(), estimators::ekf::EkfOptions{});
  ekf.Initialize(simulation::GroundTruth(DefaultWorld(), trial.imu)[0],
                 experiments::RunOptions{}.Prior());
  size_t k = 0;
  for (auto _ : state) {
    ekf.AddImu(trial.imu.samples[k]);
    if (++k == trial.imu.samples.size()) {
      state.PauseTiming();
      ekf.Initialize(simulation::GroundTruth(DefaultWorld(), trial.imu)[0],
                     experiments::RunOptions{}.Prior());
      k = 0;
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfPropagate);

/// The EKF state with as close to N features as the trial reaches in its first 40 s, and the
/// frame it was just updated with: updating with it again is the same work (the same features,
/// state size and measurements), with residuals that pass the gate.
struct UpdateFixture {
  estimators::ekf::EkfState state;
  core::FeatureFrame next;
  estimators::ekf::EkfOptions options;
};

const UpdateFixture& FixtureFor(int n) {
  static std::map<int, UpdateFixture> fixtures;
  auto it = fixtures.find(n);
  if (it != fixtures.end()) return it->second;
  UpdateFixture fx;
  fx.options.max_features = n;
  fx.options.max_groups = std::max(12, n / 5);
  fx.options.min_insert_batch = std::min(4, n);
  const simulation::TrialData& trial = DefaultTrial();
  estimators::ekf::Ekf ekf(Sensors(), fx.options);
  ekf.Initialize(simulation::GroundTruth(DefaultWorld(), trial.imu)[0],
                 experiments::RunOptions{}.Prior());
  size_t frame = 0, best = 0;
  for (size_t k = 0; k < trial.imu.samples.size() / 2; ++k) {
    ekf.AddImu(trial.imu.samples[k]);
    while (frame < trial.frames.size() && trial.frames[frame].t_ns <= trial.imu.samples[k].t_ns) {
      ekf.AddFrame(trial.frames[frame]);
      const size_t features = ekf.state().features.size();
      if (features >= best) {
        best = features;
        fx.state = ekf.state();
        fx.next = trial.frames[frame];
      }
      ++frame;
    }
  }
  return fixtures.emplace(n, std::move(fx)).first->second;
}

void BM_EkfUpdate(benchmark::State& state) {
  const UpdateFixture& fx = FixtureFor(static_cast<int>(state.range(0)));
  const estimators::SensorModel sensors = Sensors();
  estimators::ekf::UpdateOutcome outcome;
  for (auto _ : state) {
    state.PauseTiming();
    estimators::ekf::EkfState s = fx.state;
    state.ResumeTiming();
    outcome = estimators::ekf::UpdateWithFrame(fx.next, sensors, fx.options, &s);
    benchmark::DoNotOptimize(s.P.data());
  }
  state.counters["features"] = static_cast<double>(fx.state.features.size());
  state.counters["updated"] = outcome.updated;
  state.counters["ended"] = outcome.ended;
  state.counters["gated"] = static_cast<double>(outcome.rejected_tracks.size());
  state.counters["n"] = fx.state.Dim();
}
BENCHMARK(BM_EkfUpdate)->Arg(30)->Arg(60)->Arg(120)->Unit(benchmark::kMicrosecond);

void BM_EkfUpdateFloor(benchmark::State& state) {
  const UpdateFixture& fx = FixtureFor(static_cast<int>(state.range(0)));
  const int n = fx.state.Dim();
  const int m = 2 * static_cast<int>(fx.state.features.size());
  const Eigen::MatrixXd K = Eigen::MatrixXd::Random(n, m) * 1e-3;
  Eigen::MatrixXd S = Eigen::MatrixXd::Random(m, m);
  S = (S * S.transpose()).eval();
  const Eigen::MatrixXd P0 = fx.state.P;
  for (auto _ : state) {
    state.PauseTiming();
    Eigen::MatrixXd P = P0;
    state.ResumeTiming();
    P.noalias() -= K * S * K.transpose();
    benchmark::DoNotOptimize(P.data());
  }
  state.counters["n"] = n;
  state.counters["m"] = m;
}
BENCHMARK(BM_EkfUpdateFloor)->Arg(30)->Arg(60)->Arg(120)->Unit(benchmark::kMicrosecond);

void BM_EkfTrial(benchmark::State& state) {
  estimators::EstimatorOptions options;
  options.ekf.max_features = static_cast<int>(state.range(0));
  options.ekf.max_groups = std::max(12, options.ekf.max_features / 5);
  experiments::TrialRecord r;
  for (auto _ : state) {
    r = experiments::RunTrial(DefaultWorld(), DefaultTrial(), "ekf", Sensors(), options,
                              experiments::RunOptions{});
    benchmark::DoNotOptimize(r.estimates.data());
  }
  state.counters["features_mean"] = r.stats.FeaturesInStateMean();
  state.counters["frames"] = static_cast<double>(r.stats.frames);
}
BENCHMARK(BM_EkfTrial)->Arg(30)->Arg(60)->Arg(120)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MakeWorld(benchmark::State& state) {
  for (auto _ : state) {
    const simulation::World w = simulation::MakeWorld(simulation::WorldOptions{});
    benchmark::DoNotOptimize(w.frames.data());
  }
}
BENCHMARK(BM_MakeWorld)->Unit(benchmark::kMillisecond);

void BM_MakeTrial(benchmark::State& state) {
  for (auto _ : state) {
    const simulation::TrialData t = simulation::MakeTrial(DefaultWorld(), OnePixel(), {1, 0, 0});
    benchmark::DoNotOptimize(t.frames.data());
  }
}
BENCHMARK(BM_MakeTrial)->Unit(benchmark::kMillisecond);

void BM_TrialMetrics(benchmark::State& state) {
  static const experiments::TrialRecord record =
      experiments::RunTrial(DefaultWorld(), DefaultTrial(), "ekf", Sensors(),
                            estimators::EstimatorOptions{}, experiments::RunOptions{});
  for (auto _ : state) {
    const experiments::TrialMetrics m = experiments::ComputeMetrics(record);
    benchmark::DoNotOptimize(m.ate_se3_rmse);
  }
}
BENCHMARK(BM_TrialMetrics)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace viomc

int main(int argc, char** argv) {
  viomc::core::RetainFreedMemory();  // as the viomc program does
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
