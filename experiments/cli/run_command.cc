/// `viomc run`: one trial of one estimator, its trajectory and metrics.
#include <Eigen/Geometry>
#include <iostream>
#include <optional>

#include "core/option_table.h"
#include "core/text_io.h"
#include "core/time.h"
#include "core/tum_io.h"
#include "core/validation.h"
#include "estimators/estimator.h"
#include "estimators/variant.h"
#include "experiments/cli/command_line.h"
#include "experiments/cli/estimator_cli.h"
#include "experiments/cli/scenario_options.h"
#include "experiments/trial_runner.h"

namespace viomc::experiments {
namespace {

/// states.csv: per frame the estimated state and the upper triangle of its 15x15 covariance.
std::string StatesCsv(const TrialRecord& record) {
  std::string out =
      "timestamp_ns,p_x,p_y,p_z,q_x,q_y,q_z,q_w,v_x,v_y,v_z,bg_x,bg_y,bg_z,ba_x,ba_y,ba_z";
  for (int r = 0; r < core::kNavDim; ++r) {
    for (int c = r; c < core::kNavDim; ++c)
      out += ",P_" + std::to_string(r) + "_" + std::to_string(c);
  }
  out += '\n';
  for (const core::NavEstimate& e : record.estimates) {
    Eigen::Quaterniond q(e.x.R_sb);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    core::AppendNumber(&out, static_cast<long long>(e.x.t_ns));
    const double values[16] = {e.x.T_sb.x(), e.x.T_sb.y(), e.x.T_sb.z(), q.x(),
                               q.y(),        q.z(),        q.w(),        e.x.V_sb.x(),
                               e.x.V_sb.y(), e.x.V_sb.z(), e.x.b_g.x(),  e.x.b_g.y(),
                               e.x.b_g.z(),  e.x.b_a.x(),  e.x.b_a.y(),  e.x.b_a.z()};
    for (double v : values) {
      out += ',';
      core::AppendResult(&out, v);  // a diverged frame's non-finite values are empty fields
    }
    for (int r = 0; r < core::kNavDim; ++r) {
      for (int c = r; c < core::kNavDim; ++c) {
        out += ',';
        core::AppendResult(&out, e.P(r, c));
      }
    }
    out += '\n';
  }
  return out;
}

/// solver.csv: per frame the smoother's iterations, times and window size (SWF only).
std::string SolverCsv(const TrialRecord& record) {
  std::string out =
      "timestamp_ns,iterations,solve_time_s,frame_time_s,window_states,landmarks,residual_blocks\n";
  for (const estimators::SolverFrameLog& s : record.stats.solver_log) {
    core::AppendNumber(&out, static_cast<long long>(s.t_ns));
    for (double v : {static_cast<double>(s.iterations), s.solve_time_s, s.frame_time_s,
                     static_cast<double>(s.window_states), static_cast<double>(s.landmarks),
                     static_cast<double>(s.residual_blocks)}) {
      out += ',';
      core::AppendNumber(&out, v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace

int RunRun(const std::vector<std::string>& args) {
  simulation::WorldOptions world_options;
  simulation::TrialOptions trial_options;
  estimators::EstimatorOptions estimator_options;
  RunOptions run;
  std::string out_dir, world_seed, seed, setting_text = "0", trial_text = "0", estimator = "ekf",
      scenario_dir;
  std::vector<std::string> variant_texts;
  double assumed_sigma_px = 1.0;
  po::options_description desc("viomc run");
  auto add = desc.add_options();
  const std::string estimator_help =
      "estimator to run (" + core::JoinNames(estimators::EstimatorNames()) + ")";
  add("estimator", po::value(&estimator)->default_value(estimator), estimator_help.c_str());
  add("variant", po::value(&variant_texts)->composing(),
      "NAME=BASE:OPTION=VALUE,...: defines --estimator NAME as the back-end BASE with other "
      "options (as in viomc sweep)");
  add("out", po::value(&out_dir), "folder to create for estimate.tum, states.csv, metrics.json");
  add("seed", po::value(&seed)->default_value("0"), "trial seed (integer >= 0)");
  add("setting", po::value(&setting_text)->default_value(setting_text),
      "setting index of the trial key (integer >= 0): with --seed and --trial, the key of trial "
      "--trial of that setting in a sweep of master seed --seed (the setting's index is in the "
      "sweep's manifest.json; give its noise options too)");
  add("trial", po::value(&trial_text)->default_value(trial_text),
      "trial index of the trial key (integer >= 0), as in a sweep's trials.csv");
  add("assumed-sigma-px", po::value(&assumed_sigma_px)->default_value(assumed_sigma_px),
      "pixel noise std the estimator assumes, px");
  AddScenarioOption(&desc, &scenario_dir);
  AddWorldOptions(&desc, &world_options, &world_seed);
  AddTrialOptions(&desc, &trial_options);
  AddRunOptions(&desc, &run);
  AddEstimatorOptions(&desc, &estimator_options);
  po::variables_map vm;
  if (!ParseCommandLine(args,
                        "usage: viomc run --estimator ekf --out DIR [--scenario DIR | "
                        "--world-seed S] [--seed N "
                        "--sigma-px P --drift-px B --attribution ETA --assumed-sigma-px Q "
                        "--ekf.max-features 60 ...]",
                        desc, &vm)) {
    return 0;
  }
  Require(!out_dir.empty(), "out", "is required");
  FinishWorldOptions(world_seed, &world_options);
  std::optional<simulation::ScenarioFolder> scenario;
  if (!scenario_dir.empty()) {
    scenario = LoadScenario(scenario_dir, vm, &world_options, &trial_options);
  }
  FinishTrialOptions(trial_options);
  FinishEstimatorOptions(estimator_options, run);
  simulation::TrialKey key;
  key.seed = ParseSeed(seed, "seed");
  key.setting = ParseSeed(setting_text, "setting");
  key.trial = ParseSeed(trial_text, "trial");
  const estimators::SensorModel sensors =
      SensorsFor(world_options, trial_options, assumed_sigma_px);
  std::vector<estimators::Variant> definitions;
  for (const std::string& text : variant_texts) {
    definitions.push_back(estimators::ParseVariant(text));
  }
  const estimators::Variant variant = estimators::FindVariant(estimator, definitions, "estimator");
  const estimators::EstimatorOptions options = variant.Resolve(estimator_options);
  // Checks the name and the options before any work (throws InvalidInput listing valid names).
  estimators::MakeEstimator(variant.base, sensors, options);
  OutputFolder out(out_dir, "out");

  simulation::World simulated;
  if (!scenario) simulated = simulation::MakeWorld(world_options);
  const simulation::World& world = scenario ? scenario->world : simulated;
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, key);
  const TrialRecord record = RunTrial(world, trial, variant.base, sensors, options, run);
  const TrialMetrics metrics = ComputeMetrics(record);
  std::vector<core::StampedPose> poses;
  for (const auto& e : record.estimates) {
    // A TUM line has no empty fields: a diverged frame's non-finite pose is left out.
    if (!e.x.R_sb.allFinite() || !e.x.T_sb.allFinite()) continue;
    poses.push_back({core::ToSeconds(e.x.t_ns), {e.x.R_sb, e.x.T_sb}});
  }
  core::WriteFileAtomic(out.staging() + "/estimate.tum", core::FormatTum(poses));
  core::WriteFileAtomic(out.staging() + "/states.csv", StatesCsv(record));
  core::WriteFileAtomic(out.staging() + "/metrics.json", metrics.ToJson());
  if (!record.stats.solver_log.empty()) {
    core::WriteFileAtomic(out.staging() + "/solver.csv", SolverCsv(record));
  }
  out.Commit();
  std::cout << estimator << " on "
            << (scenario ? "scenario " + scenario_dir
                         : "world " + std::to_string(world_options.world_seed))
            << ", trial seed " << key.seed << " setting " << key.setting << " trial " << key.trial
            << " (sigma_px " << trial_options.corruption.sigma_px << ", drift "
            << trial_options.corruption.drift_px << ", attribution "
            << trial_options.corruption.attribution << ", assumed " << assumed_sigma_px << ")\n"
            << (scenario ? NoTruthNote(*scenario, scenario_dir) : "") << metrics.BriefReport()
            << "written to " << out_dir << "\n";
  return 0;
}

}  // namespace viomc::experiments
