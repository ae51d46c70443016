/// Benchmarks of the references (docs/batch.md): one `batch` trial of the default 80 s world at
/// 1 px, and the Cramer-Rao bound of that setting. Both report CPU time (Google Benchmark's
/// "CPU" column), the budget being 60 s each.
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"
#include "estimators/estimator_options.h"
#include "experiments/cramer_rao.h"
#include "experiments/trial_runner.h"

namespace viomc {
namespace {

using bench::DefaultTrial;
using bench::DefaultWorld;
using bench::Sensors;

void BM_BatchTrial(benchmark::State& state) {
  experiments::TrialRecord r;
  for (auto _ : state) {
    r = experiments::RunTrial(DefaultWorld(), DefaultTrial(), "batch", Sensors(),
                              estimators::EstimatorOptions{}, experiments::RunOptions{});
    benchmark::DoNotOptimize(r.estimates.data());
  }
  const experiments::TrialMetrics m = experiments::ComputeMetrics(r);
  state.counters["frames"] = static_cast<double>(r.estimates.size());
  state.counters["solver_iterations"] = static_cast<double>(r.stats.solver_iterations);
  state.counters["ate_mm"] = 1e3 * m.ate_se3_rmse;
}
BENCHMARK(BM_BatchTrial)->Unit(benchmark::kSecond)->Iterations(1);

void BM_Bound(benchmark::State& state) {
  experiments::CramerRaoBound b;
  for (auto _ : state) {
    b = experiments::ComputeCramerRaoBound(DefaultWorld(), bench::OnePixel(),
                                           experiments::RunOptions{}.Prior(), {0.5});
    benchmark::DoNotOptimize(b.smoothing.data());
  }
  state.counters["frames"] = static_cast<double>(b.smoothing.size());
  state.counters["points"] = b.points;
  state.counters["front"] = b.max_front;
}
BENCHMARK(BM_Bound)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace viomc
