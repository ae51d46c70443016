/// `viomc report`: the paper's figures, the estimators side by side and the paper's findings
/// checked, from one sweep folder (docs/design.md sections 6, 8, 9).
///
/// The work is split in two. This command reads the sweep with the sweep's own parsers
/// (manifest.h, checkpoint.h): the manifest, and each setting's checkpoint in state/, which is the
/// authoritative copy of a sweep's results and the only one that exists for a sweep that was
/// stopped before its first derived files were written. From the exact per-frame sums it derives
/// what needs care or the project's own code:
///   - ||Sigma(t)||_F per frame, Sigma(t) = S(t) / (N(t) - 1), from the 2^-72 fixed-point sums;
///   - the average NEES per frame with its chi-square 95% band for the N(t) trials that reached
///     the frame, [Q(0.025, N d) / N, Q(0.975, N d) / N], by evaluation::AverageNeesBand (exact
///     quantiles; no scipy needed on the Python side);
///   - per frame the trace of the sample second moment M(t) = S(t) / N(t) of the position and
///     of the rotation error, and the sweep's Cramer-Rao bounds (bound/SETTING.csv of
///     `viomc sweep --bound`) of the settings that have one, for the efficiency (section 6.2);
///   - the ground-truth path and the body-frame inputs of the sweep's world, simulated again from
///     the manifest's world options with the same code and seed as the sweep.
/// Everything goes into one file, report_data.json, with each trial's metrics and wall time. The
/// plotting script experiments/report/report.py (Debian's matplotlib and numpy, always run with
/// /usr/bin/python3) turns that file into figures/, index.html and report.md.
///
/// The script is looked up next to the binary first (report/report.py, an installed layout), then
/// in the source tree whose path CMake compiles in (VIOMC_REPORT_SCRIPT), so a build tree works
/// without installing anything.
///
/// The output folder is created through OutputFolder: a folder that is not a sweep, or a failing
/// script, leaves nothing behind.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/random.h"
#include "core/text_io.h"
#include "core/time.h"
#include "estimators/estimator.h"
#include "evaluation/chi_square.h"
#include "evaluation/statistics.h"
#include "experiments/cli/command_line.h"
#include "experiments/cli/scenario_options.h"
#include "experiments/result_files.h"
#include "simulation/scenario_folder.h"
#include "simulation/trajectory.h"

#ifndef VIOMC_REPORT_SCRIPT
#define VIOMC_REPORT_SCRIPT ""
#endif

extern char** environ;

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// What `viomc report` needs.
struct ReportOptions {
  std::string in_dir;                       ///< the sweep folder
  std::string out_dir;                      ///< the report folder to create
  std::string python = "/usr/bin/python3";  ///< Debian's interpreter, which has matplotlib
  int dpi = 200;                            ///< PNG resolution, [72, 1200]
  int trajectory_points = 4000;             ///< samples of the path handed to the plot, [100, 1e6]
  /// The estimator the others' per-trial differences are taken against; "": the sweep's first.
  std::string baseline;

  /// True when every field is in range; otherwise says why (starting with the option name).
  bool IsValid(std::string* why) const {
    if (in_dir.empty()) return *why = "in: is required", false;
    if (out_dir.empty()) return *why = "out: is required", false;
    if (python.empty()) return *why = "python: is empty", false;
    if (dpi < 72 || dpi > 1200) return *why = "dpi: must be in [72, 1200]", false;
    if (trajectory_points < 100 || trajectory_points > 1000000) {
      return *why = "trajectory-points: must be in [100, 1000000]", false;
    }
    return true;
  }
};

/// The plotting script: installed next to the binary, else the source tree's.
std::string FindScript() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / "report" / "report.py";
    if (fs::exists(installed, ec)) return installed.string();
  }
  const std::string compiled = VIOMC_REPORT_SCRIPT;
  if (!compiled.empty() && fs::exists(compiled, ec)) return compiled;
  throw std::runtime_error("the plotting script report.py is neither next to the binary nor at '" +
                           compiled + "'");
}

/// The world options the sweep ran with, parsed back from the manifest's configuration.
simulation::TrajectoryOptions SweepTrajectory(const Manifest& manifest, uint64_t* world_seed) {
  simulation::WorldOptions world;
  std::string world_seed_text;
  po::options_description desc;
  AddWorldOptions(&desc, &world, &world_seed_text);
  std::vector<std::string> args;
  for (const auto& option : desc.options()) {
    const auto it = manifest.configuration.find(option->long_name());
    if (it != manifest.configuration.end()) args.push_back("--" + it->first + "=" + it->second);
  }
  po::variables_map vm;
  ParseCommandLine(args, "", desc, &vm);
  FinishWorldOptions(world_seed_text, &world);
  *world_seed = world.world_seed;
  return world.trajectory;
}

std::vector<simulation::TrajectorySample> SweepSamples(const Manifest& manifest,
                                                       uint64_t* world_seed);

/// The manifest of `dir`, or InvalidInput when `dir` is not a sweep folder.
Manifest ReadManifest(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw core::InvalidInput("--in: '" + dir + "' is not a folder");
  const std::string path = ManifestPath(dir);
  if (!fs::is_regular_file(path, ec)) {
    throw core::InvalidInput("--in: '" + dir + "' is not a sweep folder (no manifest.json)");
  }
  const Manifest manifest = Manifest::FromJson(core::ReadFile(path), path);
  try {
    uint64_t world_seed = 0;
    SweepTrajectory(manifest, &world_seed);  // its options are checked before any work
  } catch (const core::InvalidInput& e) {
    throw core::InvalidInput(path + ": configuration: " + e.what());
  }
  if (!manifest.scenario.empty()) {  // the scenario folder too, before any work
    uint64_t world_seed = 0;
    SweepSamples(manifest, &world_seed);
  }
  return manifest;
}

json Vec3Json(const core::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

/// The trajectory of the sweep's world: simulated again from the manifest's world options, or
/// the ground truth and true IMU of its --scenario folder (refused when the folder is gone, has
/// changed since the sweep, or holds no ground truth).
std::vector<simulation::TrajectorySample> SweepSamples(const Manifest& manifest,
                                                       uint64_t* world_seed) {
  const simulation::TrajectoryOptions options = SweepTrajectory(manifest, world_seed);
  if (manifest.scenario.empty()) {
    // The same stream MakeWorld draws the trajectory from (simulation/scenario.cc).
    core::RandomStream rng(*world_seed, "trajectory");
    return simulation::SimulateTrajectory(options, &rng);
  }
  const std::string& dir = manifest.scenario;
  simulation::ScenarioFolder scenario;
  try {
    scenario = simulation::ReadScenarioFolder(dir);
  } catch (const core::InvalidInput& e) {
    throw core::InvalidInput("--in: the sweep ran on the scenario folder " + dir +
                             ", which cannot be read now: " + e.what());
  }
  const auto it = manifest.configuration.find("scenario-checksum");
  if (it == manifest.configuration.end() || it->second != scenario.checksum) {
    throw core::InvalidInput("--in: the scenario folder " + dir +
                             " has changed since the sweep (checksum " + scenario.checksum +
                             ", the manifest's " +
                             (it == manifest.configuration.end() ? "none" : it->second) + ")");
  }
  if (!scenario.has_truth) {
    throw core::InvalidInput("--in: the sweep ran on " + dir +
                             ", which has no ground truth: it has no metrics to report");
  }
  const core::Vec3 gravity = scenario.world.options.gravity_s();
  for (simulation::TrajectorySample& s : scenario.world.trajectory) {
    // The inputs the report plots: alpha_b = R_sb^T alpha_s = accel_b + R_sb^T g, omega_b.
    s.alpha_s = s.R_sb * s.accel_b + gravity;
    s.omega_s = s.R_sb * s.gyro_b;
  }
  return scenario.world.trajectory;
}

/// The ground-truth path and the body-frame inputs, thinned to about `points` samples.
json TrajectoryJson(const Manifest& manifest, int points) {
  uint64_t world_seed = 0;
  const auto samples = SweepSamples(manifest, &world_seed);
  const size_t step = std::max<size_t>(1, samples.size() / points);
  json t = json::array(), T = json::array(), accel = json::array(), omega = json::array();
  for (size_t k = 0; k < samples.size(); k += step) {
    const auto& s = samples[k];
    t.push_back(1e-9 * static_cast<double>(s.t_ns));
    T.push_back(Vec3Json(s.T_sb));
    accel.push_back(Vec3Json(s.R_sb.transpose() * s.alpha_s));
    omega.push_back(Vec3Json(s.R_sb.transpose() * s.omega_s));
  }
  json out = {
      {"world_seed", manifest.scenario.empty() ? json(world_seed) : json()},  // null: a scenario
      {"duration_s", manifest.scenario.empty() ? SweepTrajectory(manifest, &world_seed).duration_s
                                               : static_cast<double>(samples.back().t_ns) /
                                                     static_cast<double>(core::kNsPerSecond)},
      {"path_length_m", simulation::PathLength(samples)},
      {"t", t},
      {"T_sb", T},
      {"alpha_b", accel},
      {"omega_b", omega}};
  if (!manifest.scenario.empty()) out["scenario"] = manifest.scenario;
  return out;
}

/// Per-frame series of one setting and estimator: covariance norm, average NEES and bands.
json FrameSeriesJson(const ExactSums& sums) {
  const evaluation::ErrorMomentSums moments = sums.ToErrorMoments();
  const evaluation::NeesSums nees = sums.ToNeesSums();
  json out;
  out["cov_norm"] = moments.FrobeniusNorms();
  out["error_count"] = moments.count;
  std::map<int64_t, std::pair<evaluation::ChiSquareBand, evaluation::ChiSquareBand>> bands;
  json pose = json::array(), state = json::array(), count = json::array();
  json pose_lo = json::array(), pose_hi = json::array();
  json state_lo = json::array(), state_hi = json::array();
  for (size_t f = 0; f < nees.count.size(); ++f) {
    const int64_t n = nees.count[f];
    const evaluation::Nees average = nees.Average(f);
    count.push_back(n);
    pose.push_back(average.pose);
    state.push_back(average.state);
    if (n < 1) {
      for (json* j : {&pose_lo, &pose_hi, &state_lo, &state_hi}) j->push_back(nullptr);
      continue;
    }
    auto it = bands.find(n);
    if (it == bands.end()) {
      const int trials = static_cast<int>(n);
      it = bands
               .emplace(n, std::make_pair(evaluation::AverageNeesBand(6, trials),
                                          evaluation::AverageNeesBand(9, trials)))
               .first;
    }
    pose_lo.push_back(it->second.first.lower);
    pose_hi.push_back(it->second.first.upper);
    state_lo.push_back(it->second.second.lower);
    state_hi.push_back(it->second.second.upper);
  }
  out["nees_count"] = count;
  out["nees_pose"] = pose;
  out["nees_state"] = state;
  out["nees_pose_band"] = {pose_lo, pose_hi};
  out["nees_state_band"] = {state_lo, state_hi};
  return out;
}

/// The back-ends whose trials are judged on their Smoothed() trajectory (docs/batch.md), so that
/// their efficiency divides by the smoothing bound; every other one is causal (filtering bound).
const std::vector<std::string>& SmoothingBackEnds() {
  static const std::vector<std::string> names = {"batch"};
  return names;
}

/// "smoothing" when `estimator` (a back-end, or a variant with its base in the manifest as
/// NAME.base) smooths, else "filtering": the bound its efficiency is taken against.
std::string BoundKindOf(const Manifest& manifest, const std::string& estimator) {
  const auto base = manifest.configuration.find(estimator + ".base");
  const std::string back_end = base == manifest.configuration.end() ? estimator : base->second;
  const auto& smoothing = SmoothingBackEnds();
  return std::find(smoothing.begin(), smoothing.end(), back_end) != smoothing.end() ? "smoothing"
                                                                                    : "filtering";
}

/// The per-frame traces of one bound kind of a setting (bound/SETTING.csv).
struct BoundTraces {
  std::vector<int64_t> frame;
  std::vector<double> trace_rot, trace_pos;
};

/// The bounds of a sweep folder: per bound.csv row, its sigma_p and both kinds; `note` says why
/// there are none ("" when there are).
struct SweepBounds {
  std::vector<std::pair<double, std::map<std::string, BoundTraces>>> by_sigma;
  std::string note;
};

/// Calls row(fields, "path:line") for every line of a CSV file after its header.
template <typename Row>
void ForEachCsvRow(const std::string& path, Row row) {
  const std::string text = core::ReadFile(path);
  size_t start = 0;
  for (int line = 1; start < text.size(); ++line) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view fields(text.data() + start, end - start);
    start = end + 1;
    if (line > 1 && !fields.empty()) {
      row(core::SplitFields(fields, ','), path + ":" + std::to_string(line));
    }
  }
}

/// bound/SETTING.csv (experiments/cramer_rao.h FormatBoundCsv) by kind; InvalidInput naming
/// file:line on a malformed line.
std::map<std::string, BoundTraces> ReadBoundFile(const std::string& path) {
  std::map<std::string, BoundTraces> out;
  ForEachCsvRow(path, [&](const std::vector<std::string_view>& fields, const std::string& where) {
    if (fields.size() != 10 || (fields[1] != "smoothing" && fields[1] != "filtering")) {
      throw core::InvalidInput(where + ": expected t_s,smoothing|filtering and 8 numbers");
    }
    const int64_t t_ns = std::llround(core::ParseFinite(fields[0], where, "t_s") * 1e9);
    if (t_ns < 0 || t_ns % core::kFramePeriodNs != 0) {
      throw core::InvalidInput(where + ": t_s is not a frame time");
    }
    BoundTraces& b = out[std::string(fields[1])];
    b.frame.push_back(t_ns / core::kFramePeriodNs);
    b.trace_rot.push_back(core::ParseFinite(fields[8], where, "trace_rot_rad2"));
    b.trace_pos.push_back(core::ParseFinite(fields[9], where, "trace_pos_m2"));
  });
  if (!out.count("smoothing") || !out.count("filtering")) {
    throw core::InvalidInput(path + ": lacks the smoothing or the filtering bound");
  }
  return out;
}

/// The bounds `viomc sweep --bound` wrote into `dir`, or a note saying why there are none.
SweepBounds ReadSweepBounds(const std::string& dir) {
  SweepBounds bounds;
  const std::string again =
      " (viomc sweep --resume --bound --out " + dir + " with the sweep's options writes them)";
  const std::string summary = dir + "/bound.csv";
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) {
    bounds.note = "this sweep ran without --bound: no Cramer-Rao bound, no efficiency" + again;
    return bounds;
  }
  std::vector<std::pair<double, std::string>> files;
  ForEachCsvRow(summary,
                [&](const std::vector<std::string_view>& fields, const std::string& where) {
                  if (fields.size() < 2)
                    throw core::InvalidInput(where + ": expected setting,sigma_px,...");
                  files.emplace_back(core::ParseFinite(fields[1], where, "sigma_px"),
                                     dir + "/bound/" + std::string(fields[0]) + ".csv");
                });
  for (const auto& [sigma, file] : files) {
    if (!fs::is_regular_file(file, ec)) {
      bounds.by_sigma.clear();
      bounds.note = "bound.csv has no per-frame bounds (no " + file +
                    ": written before viomc sweep --bound wrote them), so no efficiency" + again;
      return bounds;
    }
    bounds.by_sigma.emplace_back(sigma, ReadBoundFile(file));
  }
  return bounds;
}

/// The bound of a setting: that of its sigma_p for a white-noise setting, else none.
const std::map<std::string, BoundTraces>* BoundOf(const SweepBounds& bounds,
                                                  const SweepSetting& setting) {
  if (setting.drift_px > 0.0 || setting.attribution > 0.0) return nullptr;
  for (const auto& [sigma, traces] : bounds.by_sigma) {
    if (sigma == setting.sigma_px) return &traces;
  }
  return nullptr;
}

json BoundJson(const std::map<std::string, BoundTraces>& traces) {
  json out = json::object();
  for (const auto& [kind, b] : traces) {
    out[kind] = {{"frame", b.frame}, {"trace_rot", b.trace_rot}, {"trace_pos", b.trace_pos}};
  }
  return out;
}

/// Per frame tr M(t) of the rotation and position blocks, M(t) = S(t) / N(t) the sample second
/// moment of the error (not Sigma(t): the bound is on E[e e^T]); null where N(t) = 0.
void AddSecondMoments(const ExactSums& sums, json* entry) {
  const evaluation::ErrorMomentSums moments = sums.ToErrorMoments();
  json rot = json::array(), pos = json::array();
  for (size_t f = 0; f < moments.frames(); ++f) {
    const int64_t n = moments.count[f];
    const double inverse = n > 0 ? 1.0 / static_cast<double>(n) : NAN;
    rot.push_back(inverse * moments.sum_eeT[f].block<3, 3>(core::kRot, core::kRot).trace());
    pos.push_back(inverse * moments.sum_eeT[f].block<3, 3>(core::kPos, core::kPos).trace());
  }
  (*entry)["second_moment_trace_rot"] = std::move(rot);
  (*entry)["second_moment_trace_pos"] = std::move(pos);
}

/// One trial: its number, divergence, wall time and one key per metric (trials.csv's names).
json TrialJson(const TrialRow& r) {
  json j = {{"trial", r.trial},
            {"diverged", r.metrics.diverged},
            {"diverged_reason", r.metrics.diverged_reason},
            {"wall_time_s", r.metrics.wall_time_s}};
  for (const MetricColumn& c : TrialMetricColumns()) {
    j[c.name] = c.IsInteger() ? json(r.metrics.*c.integer) : json(r.metrics.*c.real);
  }
  return j;
}

/// The per-trial metrics, in trials.csv column order, for the script to label and plot them.
json MetricsJson() {
  json list = json::array();
  for (const MetricColumn& c : TrialMetricColumns()) {
    list.push_back(
        {{"name", c.name}, {"unit", c.unit}, {"brief", c.brief}, {"integer", c.IsInteger()}});
  }
  return list;
}

/// The metrics of the paired-difference table (trials.csv names).
const std::vector<std::string>& PairedMetrics() {
  static const std::vector<std::string> names = {"ate_se3_rmse", "nees_pose_mean"};
  return names;
}

/// Per estimator other than `baseline`, per metric of PairedMetrics(): the mean and 95% interval
/// of the per-trial difference estimator - baseline over the trials both finished without
/// diverging (the same trial numbers: the same simulated inputs).
json PairedJson(const SettingResults& results, const std::vector<std::string>& estimators,
                const std::string& baseline) {
  std::vector<const MetricColumn*> columns;
  for (const std::string& name : PairedMetrics()) {
    for (const MetricColumn& c : TrialMetricColumns()) {
      if (c.name == name && !c.IsInteger()) columns.push_back(&c);
    }
  }
  if (columns.size() != PairedMetrics().size()) {
    throw std::logic_error("PairedMetrics() names a metric that is not a real column");
  }
  // value[estimator][metric][trial], NaN for a diverged or missing trial.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, std::vector<std::map<int, double>>> value;
  for (const TrialRow& r : results.rows) {
    auto& by_metric = value[r.estimator];
    by_metric.resize(columns.size());
    for (size_t m = 0; m < columns.size(); ++m) {
      by_metric[m][r.trial] = r.metrics.diverged ? nan : r.metrics.*(columns[m]->real);
    }
  }
  json out = json::object();
  for (const std::string& e : estimators) {
    if (e == baseline || !value.count(e) || !value.count(baseline)) continue;
    json entry = json::object();
    for (size_t m = 0; m < columns.size(); ++m) {
      std::vector<double> a, b;
      for (const auto& [trial, v] : value[baseline][m]) {
        const auto it = value[e][m].find(trial);
        if (it == value[e][m].end()) continue;
        a.push_back(it->second);
        b.push_back(v);
      }
      const evaluation::PairedDifference d = evaluation::PairedDifferenceOf(a, b);
      auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
      entry[columns[m]->name] = {{"count", d.count},
                                 {"mean", number(d.mean)},
                                 {"lower", number(d.lower)},
                                 {"upper", number(d.upper)}};
    }
    out[e] = std::move(entry);
  }
  return out;
}

/// Everything the script plots, read from the sweep folder.
json ReportData(const std::string& dir, const Manifest& manifest, int trajectory_points,
                const std::string& baseline) {
  json data;
  data["sweep"] = {{"folder", fs::absolute(dir).lexically_normal().string()},
                   {"preset", manifest.preset},
                   {"version", manifest.program_version},
                   {"git_commit", manifest.git_commit},
                   {"estimators", manifest.estimators},
                   {"trials", manifest.trials},
                   {"seed", manifest.seed},
                   {"world_seed", manifest.scenario.empty() ? json(manifest.world_seed) : json()},
                   {"shard", manifest.shard},
                   {"num_shards", manifest.num_shards},
                   {"configuration", manifest.configuration}};
  data["known_estimators"] = estimators::EstimatorNames();
  data["frame_period_s"] = static_cast<double>(core::kFramePeriodNs) / core::kNsPerSecond;
  data["metrics"] = MetricsJson();
  data["baseline"] = baseline;
  data["paired_metrics"] = PairedMetrics();
  const SweepBounds bounds = ReadSweepBounds(dir);
  data["bound_note"] = bounds.note;
  json settings = json::array();
  for (const SweepSetting& setting : manifest.settings) {
    const auto* bound = BoundOf(bounds, setting);
    const SettingResults results = LoadSettingResults(dir, setting.index, manifest.estimators);
    json s = {{"index", setting.index},
              {"name", setting.name},
              {"experiment", setting.experiment},
              {"sigma_px", setting.sigma_px},
              {"drift_px", setting.drift_px},
              {"attribution", setting.attribution},
              {"assumed_sigma_px", setting.assumed_sigma_px},
              {"trials_done", results.trials_done.size()}};
    json by_estimator = json::object();
    for (size_t e = 0; e < manifest.estimators.size(); ++e) {
      json trials = json::array();
      for (const TrialRow& r : results.rows) {
        if (r.estimator == manifest.estimators[e]) trials.push_back(TrialJson(r));
      }
      json entry = FrameSeriesJson(results.sums[e]);
      // The chi-square 95% band of an average over these trials, per NEES block dimension.
      json block_bands = json::object();
      for (int dof : {1, 2, 3, 6}) {
        const evaluation::ChiSquareBand band =
            trials.empty() ? evaluation::ChiSquareBand{NAN, NAN}
                           : evaluation::AverageNeesBand(dof, static_cast<int>(trials.size()));
        block_bands[std::to_string(dof)] = {band.lower, band.upper};
      }
      entry["nees_block_bands"] = std::move(block_bands);
      if (bound) {
        AddSecondMoments(results.sums[e], &entry);
        entry["bound_kind"] = BoundKindOf(manifest, manifest.estimators[e]);
      }
      entry["trials"] = std::move(trials);
      by_estimator[manifest.estimators[e]] = std::move(entry);
    }
    s["estimators"] = std::move(by_estimator);
    s["bound"] = bound ? BoundJson(*bound) : json(nullptr);
    s["paired"] = PairedJson(results, manifest.estimators, baseline);
    settings.push_back(std::move(s));
  }
  data["settings"] = std::move(settings);
  data["trajectory"] = TrajectoryJson(manifest, trajectory_points);
  return data;
}

/// Runs argv[0] with the arguments and waits; its exit status (-1 when it did not start or died).
int RunProgram(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int RunReportCommand(const std::vector<std::string>& args) {
  ReportOptions options;
  po::options_description desc("viomc report");
  auto add = desc.add_options();
  add("in", po::value(&options.in_dir), "the sweep folder to report on");
  add("out", po::value(&options.out_dir), "the report folder to create (must not exist)");
  add("python", po::value(&options.python)->default_value(options.python),
      "the Python interpreter with matplotlib (Debian's)");
  add("dpi", po::value(&options.dpi)->default_value(options.dpi), "PNG resolution");
  add("trajectory-points",
      po::value(&options.trajectory_points)->default_value(options.trajectory_points),
      "samples of the ground-truth path in the trajectory figure");
  add("baseline", po::value(&options.baseline),
      "the estimator (or variant) the paired-difference table compares the others with "
      "(default: the sweep's first)");
  po::variables_map vm;
  if (!ParseCommandLine(args, "usage: viomc report --in SWEEP_DIR --out REPORT_DIR", desc, &vm)) {
    return 0;
  }
  std::string why;
  if (!options.IsValid(&why)) throw core::InvalidInput("--" + why);
  const Manifest manifest = ReadManifest(options.in_dir);
  if (options.baseline.empty()) options.baseline = manifest.estimators.front();
  Require(std::find(manifest.estimators.begin(), manifest.estimators.end(), options.baseline) !=
              manifest.estimators.end(),
          "baseline",
          "'" + options.baseline + "' is not an estimator of this sweep (it ran " +
              core::JoinNames(manifest.estimators) + ")");
  const std::string script = FindScript();
  std::error_code ec;
  if (!fs::exists(options.python, ec)) {
    throw core::InvalidInput("--python: '" + options.python +
                             "' does not exist (install python3-matplotlib)");
  }

  OutputFolder out(options.out_dir, "out");
  const json data =
      ReportData(options.in_dir, manifest, options.trajectory_points, options.baseline);
  core::WriteFileAtomic(out.staging() + "/report_data.json", data.dump() + "\n");
  const int status =
      RunProgram({options.python, script, "--data", out.staging() + "/report_data.json", "--out",
                  out.staging(), "--dpi", std::to_string(options.dpi)});
  if (status != 0) {
    throw std::runtime_error("the plotting script " + script + " failed (exit status " +
                             std::to_string(status) + "); nothing written");
  }
  out.Commit();
  std::cout << "report of " << options.in_dir << " written to " << options.out_dir << "\n  open "
            << (fs::absolute(options.out_dir) / "index.html").string() << "\n";
  return 0;
}

}  // namespace viomc::experiments
