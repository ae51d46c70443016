#include "experiments/sweep.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "core/text_io.h"
#include "estimators/estimator.h"
#include "evaluation/consistency.h"
#include "experiments/sweep_folder.h"
#include "experiments/sweep_presets.h"

namespace viomc::experiments {
namespace {

using core::InvalidInput;
using Clock = std::chrono::steady_clock;

std::string Num(double v) {
  std::string s;
  core::AppendNumber(&s, v);
  return s;
}

std::string Join(const std::vector<std::string>& v, const char* separator) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : separator) + s;
  return out;
}

/// "1 h 02 min", "3 min 05 s", "42 s".
std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buffer[64];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ld h %02ld min", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof(buffer), "%ld min %02ld s", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%ld s", s);
  }
  return buffer;
}

/// Everything a worker needs, fixed before the workers start.
struct Plan {
  SweepPreset preset;
  std::vector<std::string> estimators;  ///< the variants' names, in their canonical order
  std::vector<estimators::Variant> variants;
  std::vector<estimators::EstimatorOptions> options;  ///< each variant's resolved options
  int trials = 0;
  Manifest manifest;
};

/// The results of one unit: a row and exact sums per estimator.
struct UnitResult {
  int position = 0, trial = 0;
  std::vector<TrialRow> rows;
  std::vector<ExactSums> sums;
  int failed = 0;  ///< estimator trials that threw (Divergence::kException)
};

/// Simulates one trial once and runs every estimator on it. Never throws: a failure is a row.
UnitResult RunUnit(const simulation::World& world, const SweepOptions& options, const Plan& plan,
                   int position, int trial) {
  UnitResult out;
  out.position = position;
  out.trial = trial;
  const SweepSetting& setting = plan.preset.settings[position];
  simulation::TrialOptions trial_options = options.trial;
  trial_options.corruption.sigma_px = setting.sigma_px;
  trial_options.corruption.drift_px = setting.drift_px;
  trial_options.corruption.attribution = setting.attribution;
  simulation::TrialKey key;
  key.seed = options.seed;
  key.setting = static_cast<uint64_t>(setting.index);
  key.trial = static_cast<uint64_t>(trial);
  simulation::TrialData data;
  std::string data_error;
  try {
    data = simulation::MakeTrial(world, trial_options, key);
  } catch (const std::exception& e) {
    data_error = std::string("simulation: ") + e.what();
  }
  for (size_t v = 0; v < plan.variants.size(); ++v) {
    const std::string& name = plan.estimators[v];
    auto fail = [&](const std::string& why) {
      out.rows.push_back({name, trial, TrialMetrics::Failed(why)});
      out.sums.emplace_back();
      ++out.failed;
    };
    if (!data_error.empty()) {
      fail(data_error);
      continue;
    }
    try {
      const estimators::SensorModel sensors = SensorsFor(
          world.options, trial_options, setting.assumed_sigma_px * options.assumed_sigma_scale);
      const TrialRecord record =
          RunTrial(world, data, plan.variants[v].base, sensors, plan.options[v], options.run);
      std::vector<evaluation::Vec9> errors;
      std::vector<evaluation::Nees> nees;
      errors.reserve(record.estimates.size());
      nees.reserve(record.estimates.size());
      for (size_t i = 0; i < record.estimates.size(); ++i) {
        errors.push_back(evaluation::StateError(record.truth[i], record.estimates[i].x));
        nees.push_back(evaluation::ComputeNees(record.truth[i], record.estimates[i]));
      }
      out.rows.push_back({name, trial, ComputeMetrics(record)});
      out.sums.push_back(ExactSums::OfTrial(errors, nees));
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  return out;
}

/// Progress on stderr: a redrawn bar on a terminal, or a line per finished setting.
class Progress {
 public:
  Progress(ProgressMode mode, int total, int before, int estimators)
      : total_(total), before_(before), estimators_(estimators), start_(Clock::now()) {
    if (mode == ProgressMode::kAuto) mode = isatty(2) ? ProgressMode::kBar : ProgressMode::kLines;
    mode_ = mode;
  }

  /// Redraws the bar (bar mode only).
  void Update(int done_now) {
    if (mode_ != ProgressMode::kBar) return;
    const int done = before_ + done_now;
    const int width = 30;
    const int filled = total_ ? width * done / total_ : width;
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r[%s] %d/%d trials  %s  ", bar.c_str(), done * estimators_,
                 total_ * estimators_, RateAndEta(done_now).c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

  /// One line for a finished setting (lines mode), or nothing.
  void SettingDone(const std::string& name, int done_now) {
    if (mode_ != ProgressMode::kLines) return;
    std::fprintf(stderr, "setting %s done: %d/%d trials, %s\n", name.c_str(),
                 (before_ + done_now) * estimators_, total_ * estimators_,
                 RateAndEta(done_now).c_str());
    std::fflush(stderr);
  }

  /// Ends the bar's line (also when the sweep is left by an error, so that its message starts a
  /// line of its own).
  void Finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }
  ~Progress() { Finish(); }

 private:
  std::string RateAndEta(int done_now) const {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double rate = elapsed > 0 ? done_now * estimators_ / elapsed : 0.0;
    const int left = (total_ - before_ - done_now) * estimators_;
    char buffer[96];
    std::snprintf(buffer, sizeof(buffer), "%.2f trials/s, %s left", rate,
                  rate > 0 ? Duration(left / rate).c_str() : "?");
    return buffer;
  }

  ProgressMode mode_;
  int total_, before_, estimators_;
  Clock::time_point start_;
  bool drawn_ = false;
};

/// A setting some of whose units are still to run.
struct ActiveSetting {
  SettingResults results;
  int pending = 0;      ///< units of this run not yet folded in
  bool loaded = false;  ///< its checkpoint has been read
  bool dirty = false;   ///< changed since the last checkpoint
};

/// The units of `units` whose trial is not in its setting's checkpoint yet, in the same order.
std::vector<std::pair<int, int>> PendingUnits(const std::string& dir, const Plan& plan,
                                              const std::vector<std::pair<int, int>>& units) {
  const int num_settings = static_cast<int>(plan.preset.settings.size());
  std::vector<std::set<int>> done(num_settings);
  for (int p = 0; p < num_settings; ++p) {
    done[p] = LoadSettingResults(dir, plan.preset.settings[p].index, plan.estimators).trials_done;
  }
  std::vector<std::pair<int, int>> pending;
  for (const auto& [p, n] : units) {
    if (!done[p].count(n)) pending.emplace_back(p, n);
  }
  return pending;
}

/// The worker pool: `jobs` std::thread workers take the pending units in order, run them and fold
/// their results into their setting; the main thread waits on it, checkpoints and reports. All
/// shared state is under one mutex; nothing a worker computes depends on which worker ran it.
class UnitPool {
 public:
  UnitPool(const simulation::World& world, const SweepOptions& options, const Plan& plan,
           const std::string& dir, std::vector<std::pair<int, int>> pending)
      : world_(world), options_(options), plan_(plan), dir_(dir), pending_(std::move(pending)) {
    for (const auto& unit : pending_) ++active_[unit.first].pending;
  }
  ~UnitPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      abort_ = true;  // only when left by an exception: the workers stop after their unit
    }
    Join();
  }

  /// Starts min(jobs, pending units) workers.
  void Start(int jobs) {
    const int n = std::min<int>(jobs, std::max<size_t>(pending_.size(), 1));
    for (int j = 0; j < n && !pending_.empty(); ++j) threads_.emplace_back([this] { Work(); });
  }

  /// What the main thread sees after a wait.
  struct Status {
    bool idle = false;              ///< no unit running and none will start
    bool setting_finished = false;  ///< a setting's last unit is in, not yet checkpointed
    int finished = 0;               ///< units finished by this run
  };
  /// Waits for a change, at most 200 ms.
  Status Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::milliseconds(200));
    Status s;
    s.idle = running_ == 0 && (next_ >= pending_.size() || StopRequested() || worker_error_);
    s.setting_finished = !settings_done_.empty();
    s.finished = finished_;
    return s;
  }

  /// Checkpointing: writes every setting changed since the last call (outside the lock), and
  /// returns the names of the settings whose last unit came in since then (their memory is
  /// released).
  std::vector<std::string> Checkpoint() {
    std::vector<std::pair<int, std::string>> writes;
    std::vector<std::string> finished_names;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [p, a] : active_) {
        if (!a.dirty) continue;
        writes.emplace_back(plan_.preset.settings[p].index, SerializeSettingResults(a.results));
        a.dirty = false;
      }
      for (int p : settings_done_) {
        finished_names.push_back(plan_.preset.settings[p].name);
        active_.erase(p);
      }
      settings_done_.clear();
    }
    for (const auto& [index, text] : writes) {
      core::WriteFileAtomic(SettingStatePath(dir_, index), text);
    }
    return finished_names;
  }

  /// Joins the workers.
  void Join() {
    for (std::thread& t : threads_) {
      if (t.joinable()) t.join();
    }
  }
  /// Rethrows what a worker could not record as a row (reading a checkpoint), if anything.
  void RethrowWorkerError() const {
    if (worker_error_) std::rethrow_exception(worker_error_);
  }

  int finished() const { return finished_; }
  int diverged() const { return diverged_; }
  int failed() const { return failed_; }

 private:
  /// With the mutex held.
  bool StopRequested() const {
    return abort_ || (options_.stop && options_.stop->load()) ||
           (options_.stop_after_units >= 0 && static_cast<int>(next_) >= options_.stop_after_units);
  }

  /// Loads the checkpoint of the setting at position p once (with the mutex held).
  void Activate(int p) {
    ActiveSetting& a = active_[p];
    if (a.loaded) return;
    a.results = LoadSettingResults(dir_, plan_.preset.settings[p].index, plan_.estimators);
    a.results.sums.resize(plan_.estimators.size());
    a.loaded = true;
  }

  void Work() {
    while (true) {
      int p = 0, n = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (worker_error_ || next_ >= pending_.size() || StopRequested()) return;
        std::tie(p, n) = pending_[next_++];
        try {
          Activate(p);
        } catch (...) {
          worker_error_ = std::current_exception();
          changed_.notify_all();
          return;
        }
        ++running_;
      }
      UnitResult unit = RunUnit(world_, options_, plan_, p, n);
      std::lock_guard<std::mutex> lock(mutex_);
      ActiveSetting& a = active_[p];
      for (size_t e = 0; e < unit.rows.size(); ++e) {
        a.results.rows.push_back(unit.rows[e]);
        a.results.sums[e].Add(unit.sums[e]);
        diverged_ += unit.rows[e].metrics.diverged;
      }
      failed_ += unit.failed;
      a.results.trials_done.insert(n);
      a.dirty = true;
      if (--a.pending == 0) settings_done_.push_back(p);
      ++finished_;
      --running_;
      changed_.notify_all();
    }
  }

  const simulation::World& world_;
  const SweepOptions& options_;
  const Plan& plan_;
  const std::string dir_;
  const std::vector<std::pair<int, int>> pending_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<int, ActiveSetting> active_;  // by position
  size_t next_ = 0;                      // the next pending unit to start
  int finished_ = 0, running_ = 0, diverged_ = 0, failed_ = 0;
  std::vector<int> settings_done_;  // positions whose last unit is in
  bool abort_ = false;
  std::exception_ptr worker_error_;
  std::vector<std::thread> threads_;
};

/// The main thread's part: checkpoints every checkpoint_interval_s, whenever a setting finishes
/// and once idle, and shows the progress, until the pool is idle.
void SuperviseUntilIdle(UnitPool* pool, Progress* progress, double checkpoint_interval_s) {
  auto last_checkpoint = Clock::now();
  while (true) {
    const UnitPool::Status status = pool->Wait();
    progress->Update(status.finished);
    const bool due =
        Clock::now() - last_checkpoint >= std::chrono::duration<double>(checkpoint_interval_s);
    if (due || status.setting_finished || status.idle) {
      for (const std::string& name : pool->Checkpoint()) {
        progress->SettingDone(name, status.finished);
      }
      last_checkpoint = Clock::now();
    }
    if (status.idle) return;
  }
}

Plan MakePlan(const SweepOptions& options) {
  Plan plan;
  plan.preset = MakePreset(options.preset);
  plan.variants = estimators::SelectVariants(options.estimators, options.variants);
  plan.trials = options.trials > 0 ? options.trials : plan.preset.default_trials;
  Manifest& m = plan.manifest;
  m.program_version = options.program_version;
  m.git_commit = options.git_commit;
  m.preset = options.preset;
  m.configuration = options.configuration;
  for (const estimators::Variant& variant : plan.variants) {
    plan.estimators.push_back(variant.name);
    plan.options.push_back(variant.Resolve(options.estimator));
    estimators::AppendVariantTexts(variant, plan.options.back(), &m.configuration);
  }
  m.configuration["preset"] = options.preset;
  m.configuration["estimators"] = Join(plan.estimators, ",");
  m.configuration["trials"] = std::to_string(plan.trials);
  m.configuration["seed"] = std::to_string(options.seed);
  // A scenario's files fix its world: no world seed to record (LoadScenario refuses one).
  if (!options.scenario) m.configuration["world-seed"] = std::to_string(options.world.world_seed);
  m.configuration["duration"] = Num(options.world.trajectory.duration_s);
  m.configuration["assumed-sigma-scale"] = Num(options.assumed_sigma_scale);
  if (options.scenario) {
    m.scenario = options.scenario_dir;
    m.configuration["scenario-checksum"] = options.scenario->checksum;
    m.configuration["scenario-truth"] =
        options.scenario->has_truth ? options.scenario->truth_file : "none";
  }
  m.settings = plan.preset.settings;
  m.estimators = plan.estimators;
  m.trials = plan.trials;
  m.seed = options.seed;
  m.world_seed = options.scenario ? 0 : options.world.world_seed;
  m.shard = options.shard;
  m.num_shards = options.num_shards;
  return plan;
}

}  // namespace

const core::OptionTable<SweepOptions>& SweepOptions::Table() {
  using O = SweepOptions;
  static const core::OptionTable<SweepOptions> table = {
      {"trials", &O::trials, core::ZeroOrInRange(2, 1000000),
       "trials per setting, >= 2 for a sample covariance (0: the preset's default)"},
      {"jobs", &O::jobs, core::InRange(1, 1024), "worker threads"},
      {"shard", &O::shard, core::CheckedAgainstAnotherField(),
       "run shard i of --num-shards, 0-based"},
      {"num-shards", &O::num_shards, core::InRange(1, 1000000), "split the trials in n shards"},
      {"assumed-sigma-scale", &O::assumed_sigma_scale, core::PositiveAtMost(1000),
       "multiplies every setting's assumed pixel noise (1: as the preset says)"},
      {"checkpoint-interval", &O::checkpoint_interval_s, core::Positive(),
       "seconds between checkpoints"},
      {"progress",
       core::Enum(&O::progress, {"auto", "bar", "lines", "quiet"}),
       {},
       "progress on stderr (auto: a bar on a terminal, one line per setting in a log):"},
  };
  return table;
}

bool SweepOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  const std::vector<std::string> presets = PresetNames();
  if (std::find(presets.begin(), presets.end(), preset) == presets.end()) {
    return fail("preset: unknown preset '" + preset + "' (valid: " + Join(presets, ", ") + ")");
  }
  try {
    for (const auto& variant : estimators::SelectVariants(estimators, variants)) {
      variant.Resolve(estimator);
    }
  } catch (const core::InvalidInput& e) {
    return fail(std::string(e.what()).substr(2));  // the message without its "--"
  }
  if (!core::CheckOptions(Table(), *this, why)) return false;
  if (shard < 0 || shard >= num_shards) {
    return fail("shard must be in [0, num-shards - 1 = " + std::to_string(num_shards - 1) +
                "] (got " + std::to_string(shard) + ")");
  }
  std::string reason;
  if (!world.IsValid(&reason) || !trial.IsValid(&reason) || !estimator.IsValid(&reason) ||
      !run.IsValid(&reason)) {
    return fail(reason);
  }
  return true;
}

std::string SweepResult::BriefReport() const {
  std::ostringstream out;
  out << units_run << " units run now (" << units_before << " already done) of " << units_total
      << ": " << estimator_trials << " estimator trials recorded, " << diverged << " diverged now ("
      << failed << " threw), in " << Duration(wall_time_s);
  if (units_run > 0 && wall_time_s > 0) {
    out.precision(3);
    out << " (" << units_run / wall_time_s << " units/s)";
  }
  out << (complete ? ", complete" : interrupted ? ", interrupted" : ", incomplete") << "\n";
  for (const SettingSummary& s : summaries) out << "  " << s.BriefReport() << "\n";
  for (const EstimatorTiming& t : timings) out << "  " << t.BriefReport() << "\n";
  return out.str();
}

SweepResult RunSweep(const std::string& out_dir, const SweepOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidInput("--" + why);
  if (out_dir.empty()) throw InvalidInput("--out: is required");
  const auto start = Clock::now();
  const Plan plan = MakePlan(options);
  const core::FolderLock lock = OpenSweepFolder(out_dir, plan.manifest, options.resume);

  const int num_settings = static_cast<int>(plan.preset.settings.size());
  const auto units = ShardUnits(num_settings, plan.trials, options.shard, options.num_shards);
  std::vector<std::pair<int, int>> pending = PendingUnits(out_dir, plan, units);
  SweepResult result;
  result.units_total = static_cast<int>(units.size());
  result.units_before = result.units_total - static_cast<int>(pending.size());

  simulation::World simulated;
  if (!pending.empty() && !options.scenario) simulated = simulation::MakeWorld(options.world);
  const simulation::World& world = options.scenario ? options.scenario->world : simulated;
  Progress progress(options.progress, result.units_total, result.units_before,
                    static_cast<int>(plan.estimators.size()));
  UnitPool pool(world, options, plan, out_dir, std::move(pending));
  pool.Start(options.jobs);
  SuperviseUntilIdle(&pool, &progress, options.checkpoint_interval_s);
  pool.Join();
  pool.Checkpoint();
  progress.Finish();
  pool.RethrowWorkerError();

  const int finished = pool.finished();
  result.units_run = finished;
  result.diverged = pool.diverged();
  result.failed = pool.failed();
  result.complete = result.units_before + finished == result.units_total;
  result.interrupted = !result.complete;
  result.estimator_trials =
      (result.units_before + finished) * static_cast<int>(plan.estimators.size());
  result.summaries =
      WriteResultFiles(out_dir, plan.manifest, result.complete && options.num_shards == 1);
  result.timings = AppendTimingMedians(out_dir, plan.manifest);
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace viomc::experiments
