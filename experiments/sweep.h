/// Monte-Carlo sweeps: every trial of every setting of a preset for every selected estimator,
/// reproducible whatever the thread count, shard split or resume point (docs/design.md sections 8,
/// 10).
///
/// Work is split into units, one per (setting, trial): a unit simulates the trial's IMU and
/// corrupted tracks once and feeds the same data to each estimator in turn, so comparisons
/// between estimators are paired. The world is simulated once and shared read-only.
///
/// Threads, not processes: the world (trajectory, cloud, perfect tracks) is shared in memory
/// without being serialized, results come back as structs, and the estimators are
/// single-threaded with no global state. `jobs` std::thread workers take the next unit from a
/// shared queue in canonical order; nothing a worker computes depends on which worker ran it.
///
/// Shards: units are numbered u = p * trials + n (p the setting's position in the preset, n the
/// trial), and shard i of n runs the units with u mod n = i, which spreads every setting over all
/// shards. Results are folded per setting into exact integer sums (exact_sums.h), so threads,
/// shards and resumed runs give byte-identical files.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/option_table.h"
#include "estimators/estimator_options.h"
#include "estimators/variant.h"
#include "experiments/result_files.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"
#include "simulation/scenario_folder.h"

namespace viomc::experiments {

/// How progress is shown on stderr.
enum class ProgressMode {
  kAuto,   ///< a redrawn bar when stderr is a terminal, else one line per finished setting
  kBar,    ///< always the bar
  kLines,  ///< always one line per finished setting
  kQuiet,  ///< nothing
};

/// Everything a sweep needs.
struct SweepOptions {
  std::string preset = "quick";  ///< one of PresetNames()
  /// Each a back-end (EstimatorNames()) or a name in `variants`; empty: the default back-ends
  /// (DefaultEstimatorNames()) and every variant.
  std::vector<std::string> estimators;
  std::vector<estimators::Variant> variants;  ///< named back-ends with option overrides
  int trials = 0;                      ///< per setting, [2, 1000000]; 0: the preset's default
  int jobs = 1;                        ///< worker threads, [1, 1024]
  uint64_t seed = 0;                   ///< master seed of the trial streams
  int shard = 0;                       ///< which shard, [0, num_shards)
  int num_shards = 1;                  ///< [1, 1000000]
  bool resume = false;                 ///< continue the sweep already in the folder
  double checkpoint_interval_s = 5.0;  ///< seconds between checkpoints, > 0
  /// Multiplies every setting's assumed pixel noise, (0, 1000]; a product beyond what an
  /// estimator accepts makes its trials fail, recorded with the reason.
  double assumed_sigma_scale = 1.0;
  ProgressMode progress = ProgressMode::kAuto;
  simulation::WorldOptions world;  ///< duration already resolved (see PresetDuration)
  /// --scenario: the world read from a scenario folder, run on instead of simulating `world`
  /// (whose options should then be the folder's, world.options); null for a simulated world.
  /// Not owned. Its checksum enters the configuration as "scenario-checksum".
  const simulation::ScenarioFolder* scenario = nullptr;
  std::string scenario_dir;        ///< the folder of `scenario`, recorded in the manifest
  simulation::TrialOptions trial;  ///< IMU noise; the corruption comes from each setting
  estimators::EstimatorOptions estimator;
  RunOptions run;
  /// Options recorded in the manifest and compared on --resume and merge, by command-line name;
  /// the sweep adds its own (preset, estimators, trials, seed, world-seed, duration, ...).
  std::map<std::string, std::string> configuration;
  std::string program_version = "unknown", git_commit;
  const std::atomic<bool>* stop = nullptr;  ///< when set true: finish the units in flight, stop
  int stop_after_units = -1;  ///< for tests: stop after this many units of this run (< 0: never)

  /// The sweep's own numeric and enum options (preset, estimators, seed and the --resume switch
  /// are declared by the command).
  static const core::OptionTable<SweepOptions>& Table();
  /// True when every field is in range; otherwise says why (starting with the option name).
  bool IsValid(std::string* why) const;
};

/// What a sweep did.
struct SweepResult {
  int units_total = 0;       ///< (setting, trial) units of this shard
  int units_before = 0;      ///< already done when the run started (--resume)
  int units_run = 0;         ///< run now
  int estimator_trials = 0;  ///< rows written: (before + run) x estimators
  int failed = 0;            ///< estimator trials that threw (recorded as diverged)
  int diverged = 0;          ///< estimator trials run now that diverged (failed included)
  bool complete = false;     ///< every unit of this shard is in
  bool interrupted = false;  ///< stopped early by `stop`
  double wall_time_s = 0.0;
  std::vector<SettingSummary> summaries;  ///< when complete and unsharded
  std::vector<EstimatorTiming> timings;   ///< per estimator, over every trial in the folder

  /// A few lines for a terminal.
  std::string BriefReport() const;
};

/// Runs (or resumes) the sweep into `out_dir`. Throws core::InvalidInput naming the option for
/// invalid options, an output folder that holds something else without --resume, or a --resume
/// into a folder written with another configuration; nothing already there is overwritten then.
SweepResult RunSweep(const std::string& out_dir, const SweepOptions& options);

}  // namespace viomc::experiments
