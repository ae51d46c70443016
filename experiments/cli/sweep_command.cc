/// `viomc sweep`: a preset's Monte-Carlo trials for every selected estimator, threaded,
/// shardable and resumable (experiments/sweep.h).
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include "core/errors.h"
#include "core/folders.h"
#include "core/text_io.h"
#include "estimators/estimator.h"
#include "experiments/cli/command_line.h"
#include "experiments/cli/estimator_cli.h"
#include "experiments/cli/scenario_options.h"
#include "experiments/cramer_rao.h"
#include "experiments/sweep.h"
#include "experiments/sweep_presets.h"

#ifndef VIOMC_VERSION
#define VIOMC_VERSION "unknown"
#endif
#ifndef VIOMC_GIT_COMMIT
#define VIOMC_GIT_COMMIT ""
#endif

namespace viomc::experiments {
namespace {

/// Set by SIGINT/SIGTERM; the sweep finishes the trials in flight and stops.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "signal handlers need lock-free flags");

extern "C" void OnStopSignal(int) {
  g_stop.store(true);
  static const char kMessage[] =
      "\nviomc sweep: stopping after the trials in flight (again to stop at once)\n";
  const ssize_t ignored = write(2, kMessage, sizeof(kMessage) - 1);  // async-signal-safe
  (void)ignored;
}

void InstallStopHandlers() {
  struct sigaction action = {};
  action.sa_handler = &OnStopSignal;
  action.sa_flags = SA_RESETHAND;  // a second Ctrl-C kills at once
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// The options that change results, by command-line name, as their tables write them; RunSweep
/// adds the sweep's own (preset, estimators, trials, seeds, duration, assumed-sigma-scale). The
/// corruption options are left out: each setting of the preset sets them.
std::map<std::string, std::string> Configuration(const SweepOptions& options) {
  std::map<std::string, std::string> texts;
  simulation::WorldOptions::ForEachTable(
      options.world, [&](const auto& part) { core::AppendOptionTexts(part, "", &texts); });
  core::AppendOptionTexts(options.trial.imu, "", &texts);
  core::AppendOptionTexts(options.run, "", &texts);
  estimators::EstimatorOptions::ForEach(
      options.estimator, [&](const std::string& name, const char*, const auto& member) {
        core::AppendOptionTexts(member, name + ".", &texts);
      });
  return texts;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  for (auto field : core::SplitFields(text, ',')) {
    if (!field.empty()) out.emplace_back(field);
  }
  return out;
}

std::string Quote(const std::string& arg) {
  if (arg.find_first_of(" \t'\"$\\") == std::string::npos && !arg.empty()) return arg;
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// The bounds of a sweep (experiments/cramer_rao.h), per white-noise setting (sigma_p > 0, no
/// drift or misattribution; each sigma_p once): bound/SETTING_NAME.csv, every frame's smoothing
/// and the grid's filtering bound as `viomc bound` writes them (what `viomc report` divides the
/// sample second moments by), then bound.csv, the RMS over frames of the smoothing and filtering
/// bounds of the position and rotation, sqrt(mean_k trace P_k). bound.csv is written last, so a
/// folder that has it has every bound/ file it names.
void WriteSweepBounds(const std::string& out_dir, const SweepPreset& preset,
                      const SweepOptions& options) {
  const simulation::World world = simulation::MakeWorld(options.world);
  std::string csv =
      "setting,sigma_px,rms_position_smoothing_m,rms_position_filtering_m,"
      "rms_rotation_smoothing_rad,rms_rotation_filtering_rad\n";
  std::vector<double> done;
  for (const SweepSetting& setting : preset.settings) {
    if (!(setting.sigma_px > 0.0) || setting.drift_px > 0.0 || setting.attribution > 0.0 ||
        std::find(done.begin(), done.end(), setting.sigma_px) != done.end()) {
      continue;
    }
    done.push_back(setting.sigma_px);
    simulation::TrialOptions trial = options.trial;
    trial.corruption.sigma_px = setting.sigma_px;
    const CramerRaoBound b = ComputeCramerRaoBound(world, trial, options.run.Prior(), {});
    if (!b.ok) continue;
    std::filesystem::create_directories(out_dir + "/bound");
    core::WriteFileAtomic(out_dir + "/bound/" + setting.name + ".csv", FormatBoundCsv(b));
    csv += setting.name + ",";
    core::AppendNumber(&csv, setting.sigma_px);
    for (int offset : {core::kPos, core::kRot}) {
      for (const auto* P : {&b.smoothing, &b.filtering}) {
        csv += ",";
        core::AppendNumber(&csv, RmsOfTrace(*P, offset));
      }
    }
    csv += "\n";
  }
  core::WriteFileAtomic(out_dir + "/bound.csv", csv);
  std::cout << "Cramer-Rao bounds of " << done.size() << " white-noise settings written to "
            << out_dir << "/bound.csv\n";
}

}  // namespace

int RunSweepCommand(const std::vector<std::string>& args) {
  SweepOptions options;
  std::string out_dir, world_seed, seed, estimators, scenario_dir;
  std::vector<std::string> variants;
  po::options_description desc("viomc sweep");
  std::string presets;
  for (const std::string& p : PresetNames()) presets += (presets.empty() ? "" : "|") + p;
  std::string all_estimators;
  for (const std::string& e : estimators::DefaultEstimatorNames()) {
    all_estimators += (all_estimators.empty() ? "" : ",") + e;
  }
  auto add = desc.add_options();
  add("preset", po::value(&options.preset), ("the settings to run: " + presets).c_str());
  add("estimators", po::value(&estimators)->default_value(all_estimators),
      "comma-separated estimators to run on every trial: back-ends and --variant names (default: "
      "these back-ends and every variant)");
  add("variant", po::value(&variants)->composing(),
      "NAME=BASE:OPTION=VALUE,...: the back-end BASE with other options, run as NAME on the same "
      "trials, e.g. swf-k20=swf:swf.window-size=20 (repeatable; `variant = ...` lines in "
      "--config)");
  add("out", po::value(&out_dir), "the sweep folder (created, or continued with --resume)");
  add("seed", po::value(&seed)->default_value("0"), "master seed of the trials (integer >= 0)");
  add("resume", po::bool_switch(&options.resume), "continue the sweep already in --out");
  AddTableOptions(&desc, &options);
  bool bound = false;
  add("bound", po::bool_switch(&bound),
      "also write bound.csv: the Cramer-Rao bound of each white-noise setting (viomc bound)");
  AddScenarioOption(&desc, &scenario_dir);
  AddWorldOptions(&desc, &options.world, &world_seed);
  AddTrialOptions(&desc, &options.trial);
  AddRunOptions(&desc, &options.run);
  AddEstimatorOptions(&desc, &options.estimator);
  po::variables_map vm;
  if (!ParseCommandLine(args,
                        "usage: viomc sweep --preset " + presets + " --out DIR [--estimators " +
                            all_estimators +
                            " --trials N --jobs J --seed S --world-seed S --duration SEC | "
                            "--scenario DIR "
                            "--shard i --num-shards n --resume]",
                        desc, &vm)) {
    return 0;
  }
  Require(vm.count("preset") > 0, "preset", "is required (valid: " + presets + ")");
  Require(!out_dir.empty(), "out", "is required");
  for (const auto& option : simulation::CorruptionOptions::Table()) {
    Require(vm[option.name].defaulted(), option.name,
            "is set by each setting of the preset in a sweep");
  }
  for (const std::string& text : variants)
    options.variants.push_back(estimators::ParseVariant(text));
  if (!vm["estimators"].defaulted()) {
    options.estimators = SplitList(estimators);
    Require(!options.estimators.empty(), "estimators",
            "names no estimator (valid: " + all_estimators + " or a --variant name)");
  }
  const SweepPreset preset = MakePreset(options.preset);
  if (vm["duration"].defaulted() && preset.default_duration_s > 0) {
    options.world.trajectory.duration_s = preset.default_duration_s;
  }
  FinishWorldOptions(world_seed, &options.world);
  std::optional<simulation::ScenarioFolder> scenario;
  if (!scenario_dir.empty()) {
    // The folder's length replaces the preset's duration; its files fix the world.
    Require(!bound, "bound", "needs the simulated world's point cloud; not with --scenario");
    scenario = LoadScenario(scenario_dir, vm, &options.world, &options.trial);
    options.scenario = &*scenario;
    options.scenario_dir = core::NormalFolderPath(scenario_dir);
  }
  FinishTrialOptions(options.trial);
  FinishEstimatorOptions(options.estimator, options.run);
  options.seed = ParseSeed(seed, "seed");
  options.configuration = Configuration(options);
  options.program_version = VIOMC_VERSION;
  options.git_commit = VIOMC_GIT_COMMIT;
  options.stop = &g_stop;
  std::string why;
  if (!options.IsValid(&why)) throw core::InvalidInput("--" + why);
  InstallStopHandlers();

  const SweepResult result = RunSweep(out_dir, options);
  if (scenario) std::cout << NoTruthNote(*scenario, scenario_dir);
  std::cout << result.BriefReport();
  if (result.interrupted) {
    std::string command = "viomc sweep";
    bool has_resume = false;
    for (const std::string& a : args) {
      command += " " + Quote(a);
      has_resume |= a == "--resume";
    }
    if (!has_resume) command += " --resume";
    std::cerr << "viomc sweep: stopped after the trials in flight; resume with: " << command
              << "\n";
    return 130;
  }
  if (bound && options.num_shards == 1) WriteSweepBounds(out_dir, preset, options);
  if (options.num_shards > 1) {
    std::cout << "shard " << options.shard << " of " << options.num_shards << " written to "
              << out_dir << "; combine the shards with: viomc merge --out DIR SHARD_DIR...\n";
  } else {
    std::cout << "written to " << out_dir << "\n";
  }
  return 0;
}

}  // namespace viomc::experiments
