#include "experiments/sweep.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "core/text_io.h"
#include "estimators/estimator.h"
#include "evaluation/consistency.h"
#include "experiments/sweep_presets.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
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
  std::vector<std::string> estimators;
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
  for (const std::string& name : plan.estimators) {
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
          RunTrial(world, data, name, sensors, options.estimator, options.run);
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

/// A setting some of whose units are still to run.
struct ActiveSetting {
  SettingResults results;
  int pending = 0;      ///< units of this run not yet folded in
  bool loaded = false;  ///< its checkpoint has been read
  bool dirty = false;   ///< changed since the last checkpoint
};

/// Units of this shard in canonical order, as (position, trial).
std::vector<std::pair<int, int>> ShardUnits(int settings, int trials, int shard, int num_shards) {
  std::vector<std::pair<int, int>> units;
  for (int p = 0; p < settings; ++p) {
    for (int n = 0; n < trials; ++n) {
      const long long u = static_cast<long long>(p) * trials + n;
      if (u % num_shards == shard) units.emplace_back(p, n);
    }
  }
  return units;
}

void RemoveStaleTemporaries(const std::string& dir) {
  std::error_code ec;
  for (const std::string& folder : {dir, dir + "/state", dir + "/stats"}) {
    if (!fs::is_directory(folder, ec)) continue;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      if (entry.path().filename().string().find(".tmp-") != std::string::npos) {
        fs::remove(entry.path(), ec);
      }
    }
  }
}

bool EmptyOrMissing(const std::string& dir) {
  std::error_code ec;
  return !fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec));
}

/// Creates `dir` holding only manifest.json, atomically (a staging sibling renamed into place).
void CreateSweepFolder(const std::string& dir, const std::string& manifest_json,
                       const std::string& option) {
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(dir), ec).lexically_normal();
  fs::create_directories(target.parent_path(), ec);
  const fs::path staging = target.parent_path() / ("." + target.filename().string() + ".partial-" +
                                                   std::to_string(static_cast<long>(getpid())));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec || access(staging.c_str(), W_OK) != 0) {
    throw InvalidInput("--" + option + ": cannot create '" + staging.string() + "'");
  }
  try {
    fs::create_directory(staging / "state");
    core::WriteFileAtomic(ManifestPath(staging.string()), manifest_json);
    if (fs::exists(target, ec)) fs::remove(target, ec);  // empty, checked by the caller
    fs::rename(staging, target);
  } catch (const std::exception& e) {
    fs::remove_all(staging, ec);
    throw core::IoError("cannot create '" + target.string() + "': " + e.what());
  }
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

  /// Ends the bar's line.
  void Finish() {
    if (drawn_) std::fprintf(stderr, "\n");
  }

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

Plan MakePlan(const SweepOptions& options) {
  Plan plan;
  plan.preset = MakePreset(options.preset);
  plan.estimators = CanonicalEstimators(options.estimators);
  plan.trials = options.trials > 0 ? options.trials : plan.preset.default_trials;
  Manifest& m = plan.manifest;
  m.program_version = options.program_version;
  m.git_commit = options.git_commit;
  m.preset = options.preset;
  m.configuration = options.configuration;
  m.configuration["preset"] = options.preset;
  m.configuration["estimators"] = Join(plan.estimators, ",");
  m.configuration["trials"] = std::to_string(plan.trials);
  m.configuration["seed"] = std::to_string(options.seed);
  m.configuration["world-seed"] = std::to_string(options.world.world_seed);
  m.configuration["duration"] = Num(options.world.trajectory.duration_s);
  m.configuration["assumed-sigma-scale"] = Num(options.assumed_sigma_scale);
  m.settings = plan.preset.settings;
  m.estimators = plan.estimators;
  m.trials = plan.trials;
  m.seed = options.seed;
  m.world_seed = options.world.world_seed;
  m.shard = options.shard;
  m.num_shards = options.num_shards;
  return plan;
}

}  // namespace

std::vector<std::string> CanonicalEstimators(const std::vector<std::string>& requested) {
  const std::vector<std::string> all = estimators::EstimatorNames();
  if (requested.empty()) return all;
  std::vector<std::string> out;
  for (const std::string& name : all) {
    if (std::find(requested.begin(), requested.end(), name) != requested.end()) out.push_back(name);
  }
  return out;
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
  const std::vector<std::string> names = estimators::EstimatorNames();
  for (const std::string& e : estimators) {
    if (std::find(names.begin(), names.end(), e) == names.end()) {
      return fail("estimators: unknown estimator '" + e + "' (valid: " + Join(names, ", ") + ")");
    }
  }
  if (trials != 0 && (trials < 2 || trials > 1000000)) {
    return fail("trials: " + std::to_string(trials) +
                " is not in [2, 1000000] (a sample covariance needs at least 2 trials)");
  }
  if (jobs < 1 || jobs > 1024)
    return fail("jobs: " + std::to_string(jobs) + " is not in [1, 1024]");
  if (num_shards < 1 || num_shards > 1000000) {
    return fail("num-shards: " + std::to_string(num_shards) + " is not in [1, 1000000]");
  }
  if (shard < 0 || shard >= num_shards) {
    return fail("shard: " + std::to_string(shard) + " is not in [0, --num-shards " +
                std::to_string(num_shards) + ")");
  }
  if (!(checkpoint_interval_s > 0)) return fail("checkpoint-interval: must be > 0 s");
  if (!(assumed_sigma_scale > 0 && assumed_sigma_scale <= 1000)) {
    return fail("assumed-sigma-scale: " + Num(assumed_sigma_scale) + " is not in (0, 1000]");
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
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) {
    throw InvalidInput("--out: '" + out_dir + "' exists and is not a folder");
  }
  if (EmptyOrMissing(out_dir)) {
    CreateSweepFolder(out_dir, plan.manifest.ToJson(), "out");
  } else if (!options.resume) {
    if (fs::exists(ManifestPath(out_dir), ec)) {
      throw InvalidInput("--out: '" + out_dir +
                         "' holds another sweep (add --resume to continue it)");
    }
    throw InvalidInput("--out: '" + out_dir + "' exists and is not empty");
  } else {
    if (!fs::exists(ManifestPath(out_dir), ec)) {
      throw InvalidInput("--resume: '" + out_dir + "' is not a sweep folder (no manifest.json)");
    }
    const Manifest there =
        Manifest::FromJson(core::ReadFile(ManifestPath(out_dir)), ManifestPath(out_dir));
    std::string diff = ConfigurationDifference(there.configuration, plan.manifest.configuration);
    if (diff.empty() && (there.shard != options.shard || there.num_shards != options.num_shards)) {
      diff = "--shard/--num-shards are " + std::to_string(there.shard) + "/" +
             std::to_string(there.num_shards) + " there, " + std::to_string(options.shard) + "/" +
             std::to_string(options.num_shards) + " here";
    }
    if (!diff.empty()) {
      throw InvalidInput("--resume: '" + out_dir +
                         "' was written with another configuration: " + diff);
    }
    if (there.program_version != options.program_version ||
        there.git_commit != options.git_commit) {
      // Not refused (a rebuilt binary of the same code is common), but results may then differ.
      std::fprintf(stderr,
                   "viomc sweep: warning: %s was started by viomc %s (commit %s), this is %s "
                   "(commit %s); byte identity holds only for the same code\n",
                   out_dir.c_str(), there.program_version.c_str(), there.git_commit.c_str(),
                   options.program_version.c_str(), options.git_commit.c_str());
    }
    RemoveStaleTemporaries(out_dir);
    fs::create_directories(out_dir + "/state", ec);
  }

  // Which units are still to run.
  const int num_settings = static_cast<int>(plan.preset.settings.size());
  const auto units = ShardUnits(num_settings, plan.trials, options.shard, options.num_shards);
  std::vector<std::set<int>> done(num_settings);
  for (int p = 0; p < num_settings; ++p) {
    done[p] =
        LoadSettingResults(out_dir, plan.preset.settings[p].index, plan.estimators).trials_done;
  }
  std::vector<std::pair<int, int>> pending;
  std::map<int, ActiveSetting> active;  // by position
  for (const auto& [p, n] : units) {
    if (done[p].count(n)) continue;
    pending.emplace_back(p, n);
    ++active[p].pending;
  }
  done.clear();
  SweepResult result;
  result.units_total = static_cast<int>(units.size());
  result.units_before = result.units_total - static_cast<int>(pending.size());

  const simulation::World world =
      pending.empty() ? simulation::World() : simulation::MakeWorld(options.world);
  std::mutex mutex;
  std::condition_variable changed;
  size_t next = 0;
  int finished = 0, running = 0;
  std::vector<int> settings_done;  // positions whose last unit is in
  const std::string dir = out_dir;
  auto activate = [&](int p) {  // with the mutex held
    ActiveSetting& a = active[p];
    if (a.loaded) return;
    a.results = LoadSettingResults(dir, plan.preset.settings[p].index, plan.estimators);
    a.results.sums.resize(plan.estimators.size());
    a.loaded = true;
  };
  auto stop_requested = [&]() {
    return (options.stop && options.stop->load()) ||
           (options.stop_after_units >= 0 && static_cast<int>(next) >= options.stop_after_units);
  };
  std::exception_ptr worker_error;
  auto worker = [&]() {
    while (true) {
      int p = 0, n = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (worker_error || next >= pending.size() || stop_requested()) return;
        std::tie(p, n) = pending[next++];
        try {
          activate(p);
        } catch (...) {
          worker_error = std::current_exception();
          changed.notify_all();
          return;
        }
        ++running;
      }
      UnitResult unit = RunUnit(world, options, plan, p, n);
      std::lock_guard<std::mutex> lock(mutex);
      ActiveSetting& a = active[p];
      for (size_t e = 0; e < unit.rows.size(); ++e) {
        a.results.rows.push_back(unit.rows[e]);
        a.results.sums[e].Add(unit.sums[e]);
        result.diverged += unit.rows[e].metrics.diverged;
      }
      result.failed += unit.failed;
      a.results.trials_done.insert(n);
      a.dirty = true;
      if (--a.pending == 0) settings_done.push_back(p);
      ++finished;
      --running;
      changed.notify_all();
    }
  };

  Progress progress(options.progress, result.units_total, result.units_before,
                    static_cast<int>(plan.estimators.size()));
  const int jobs = std::min<int>(options.jobs, std::max<size_t>(pending.size(), 1));
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs && !pending.empty(); ++j) threads.emplace_back(worker);

  // The main thread checkpoints and reports; workers only compute and fold.
  auto checkpoint = [&]() {
    std::vector<std::pair<int, std::string>> writes;
    std::vector<std::string> finished_names;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (auto& [p, a] : active) {
        if (!a.dirty) continue;
        writes.emplace_back(plan.preset.settings[p].index, SerializeSettingResults(a.results));
        a.dirty = false;
      }
      for (int p : settings_done) {
        finished_names.push_back(plan.preset.settings[p].name);
        active.erase(p);  // written above; its memory is released
      }
      settings_done.clear();
    }
    for (const auto& [index, text] : writes) {
      core::WriteFileAtomic(SettingStatePath(dir, index), text);
    }
    return finished_names;
  };
  auto last_checkpoint = Clock::now();
  while (true) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait_for(lock, std::chrono::milliseconds(200));
    const bool idle = running == 0 && (next >= pending.size() || stop_requested() || worker_error);
    const bool setting_finished = !settings_done.empty();
    const int finished_now = finished;
    lock.unlock();
    progress.Update(finished_now);
    const bool due = Clock::now() - last_checkpoint >=
                     std::chrono::duration<double>(options.checkpoint_interval_s);
    if (due || setting_finished || idle) {
      for (const std::string& name : checkpoint()) progress.SettingDone(name, finished_now);
      last_checkpoint = Clock::now();
    }
    if (idle) break;
  }
  for (std::thread& t : threads) t.join();
  checkpoint();
  progress.Finish();
  if (worker_error) std::rethrow_exception(worker_error);

  result.units_run = finished;
  result.complete = result.units_before + finished == result.units_total;
  result.interrupted = !result.complete;
  result.estimator_trials =
      (result.units_before + finished) * static_cast<int>(plan.estimators.size());
  const std::vector<SettingSummary> summaries =
      WriteResultFiles(dir, plan.manifest, result.complete && options.num_shards == 1);
  result.summaries = summaries;
  result.timings = AppendTimingMedians(dir, plan.manifest);
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

std::string MergeResult::BriefReport() const {
  std::ostringstream out;
  out << "merged " << shards << " shards, " << units << " (setting, trial) units\n";
  for (const SettingSummary& s : summaries) out << "  " << s.BriefReport() << "\n";
  for (const EstimatorTiming& t : timings) out << "  " << t.BriefReport() << "\n";
  return out.str();
}

MergeResult MergeShards(const std::string& out_dir, const std::vector<std::string>& shard_dirs) {
  if (shard_dirs.empty()) throw InvalidInput("merge: give the shard folders to merge");
  std::vector<Manifest> manifests;
  for (const std::string& d : shard_dirs) {
    std::error_code ec;
    if (!fs::exists(ManifestPath(d), ec)) {
      throw InvalidInput(d + ": not a sweep folder (no manifest.json)");
    }
    manifests.push_back(Manifest::FromJson(core::ReadFile(ManifestPath(d)), ManifestPath(d)));
  }
  const Manifest& first = manifests[0];
  const int n = first.num_shards;
  std::vector<std::string> by_shard(n);
  for (size_t i = 0; i < manifests.size(); ++i) {
    const std::string diff =
        ConfigurationDifference(first.configuration, manifests[i].configuration);
    if (!diff.empty()) {
      throw InvalidInput(shard_dirs[i] + ": another configuration than " + shard_dirs[0] + ": " +
                         diff);
    }
    if (manifests[i].num_shards != n) {
      throw InvalidInput(shard_dirs[i] + ": is one of " + std::to_string(manifests[i].num_shards) +
                         " shards, " + shard_dirs[0] + " one of " + std::to_string(n));
    }
    const int s = manifests[i].shard;
    if (!by_shard[s].empty()) {
      throw InvalidInput(shard_dirs[i] + " and " + by_shard[s] + " are both shard " +
                         std::to_string(s) + " of " + std::to_string(n));
    }
    by_shard[s] = shard_dirs[i];
  }
  std::string missing;
  for (int s = 0; s < n; ++s) {
    if (by_shard[s].empty()) missing += (missing.empty() ? "" : ", ") + std::to_string(s);
  }
  if (!missing.empty()) {
    throw InvalidInput("merge: missing shard(s) " + missing + " of " + std::to_string(n) +
                       " (shards are numbered from 0)");
  }
  if (!EmptyOrMissing(out_dir)) {
    throw InvalidInput("--out: '" + out_dir + "' exists and is not empty");
  }
  // Every shard must be complete before anything is written.
  const int num_settings = static_cast<int>(first.settings.size());
  for (int s = 0; s < n; ++s) {
    const auto units = ShardUnits(num_settings, first.trials, s, n);
    std::vector<std::set<int>> done(num_settings);
    for (int p = 0; p < num_settings; ++p) {
      done[p] =
          LoadSettingResults(by_shard[s], first.settings[p].index, first.estimators).trials_done;
    }
    int absent = 0;
    for (const auto& [p, t] : units) absent += !done[p].count(t);
    if (absent > 0) {
      throw InvalidInput(by_shard[s] + " (shard " + std::to_string(s) + " of " + std::to_string(n) +
                         ") misses " + std::to_string(absent) + " of " +
                         std::to_string(units.size()) +
                         " trials; finish it with the same command and --resume");
    }
  }
  Manifest merged = first;
  merged.shard = 0;
  merged.num_shards = 1;
  CreateSweepFolder(out_dir, merged.ToJson(), "out");
  MergeResult result;
  result.shards = n;
  try {
    for (const SweepSetting& setting : first.settings) {
      SettingResults all;
      all.setting_index = setting.index;
      all.estimators = first.estimators;
      all.sums.resize(first.estimators.size());
      for (int s = 0; s < n; ++s) {
        all.Merge(LoadSettingResults(by_shard[s], setting.index, first.estimators), by_shard[s]);
      }
      for (int t = 0; t < first.trials; ++t) {
        if (!all.trials_done.count(t)) {
          throw InvalidInput("merge: trial " + std::to_string(t) + " of setting " + setting.name +
                             " is in no shard");
        }
      }
      result.units += static_cast<int>(all.trials_done.size());
      core::WriteFileAtomic(SettingStatePath(out_dir, setting.index), SerializeSettingResults(all));
    }
    result.summaries = WriteResultFiles(out_dir, merged, true);
    result.timings = AppendTimingMedians(out_dir, merged);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(out_dir, ec);  // created above by this merge: leave nothing partial
    throw;
  }
  return result;
}

}  // namespace viomc::experiments
