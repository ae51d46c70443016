/// `viomc bound`: the Cramer-Rao bound of one setting (experiments/cramer_rao.h), per frame.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "core/text_io.h"
#include "experiments/cli/command_line.h"
#include "experiments/cli/estimator_cli.h"
#include "experiments/cli/scenario_options.h"
#include "experiments/cramer_rao.h"
#include "experiments/trial_runner.h"

namespace viomc::experiments {

int RunBoundCommand(const std::vector<std::string>& args) {
  simulation::WorldOptions world_options;
  simulation::TrialOptions trial_options;
  RunOptions run;
  BoundOptions bound_options;
  std::string out_dir, world_seed;
  po::options_description desc("viomc bound");
  auto add = desc.add_options();
  add("out", po::value(&out_dir), "folder to create for bound.csv");
  add("filter-interval", po::value(&bound_options.filter_interval_s)->default_value(0.5),
      "the filtering bound every this many seconds, s");
  AddWorldOptions(&desc, &world_options, &world_seed);
  AddTrialOptions(&desc, &trial_options);
  AddRunOptions(&desc, &run);
  po::variables_map vm;
  if (!ParseCommandLine(args,
                        "usage: viomc bound --out DIR [--world-seed S --duration SEC --sigma-px P "
                        "--prior-position-std ...]",
                        desc, &vm)) {
    return 0;
  }
  Require(!out_dir.empty(), "out", "is required");
  Require(bound_options.filter_interval_s > 0.0, "filter-interval", "must be > 0");
  Require(trial_options.corruption.sigma_px > 0.0, "sigma-px",
          "must be > 0 (exact pixels have no finite bound)");
  FinishWorldOptions(world_seed, &world_options);
  FinishTrialOptions(trial_options);
  std::string why;
  if (!run.IsValid(&why)) throw core::InvalidInput("--" + why);
  if (trial_options.corruption.drift_px > 0.0 || trial_options.corruption.attribution > 0.0) {
    std::cerr << "viomc bound: drift and misattribution are not in the bound's model; it covers "
                 "the white pixel noise and the IMU only\n";
  }
  OutputFolder out(out_dir, "out");
  const auto start = std::chrono::steady_clock::now();
  const simulation::World world = simulation::MakeWorld(world_options);
  const CramerRaoBound bound =
      ComputeCramerRaoBound(world, trial_options, run.Prior(), bound_options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!bound.ok) throw core::InvalidInput("the bound could not be computed: " + bound.why);
  core::WriteFileAtomic(out.staging() + "/bound.csv", FormatBoundCsv(bound));
  out.Commit();
  std::printf(
      "%zu frames, %d points, %d sightings, front %d, %.1f s\n"
      "RMS position bound over frames: smoothing %.4g m, filtering %.4g m\n"
      "RMS rotation bound over frames: smoothing %.4g rad, filtering %.4g rad\n"
      "bound written to %s\n",
      bound.smoothing.size(), bound.points, bound.sightings, bound.max_front, seconds,
      RmsOfTrace(bound.smoothing, core::kPos), RmsOfTrace(bound.filtering, core::kPos),
      RmsOfTrace(bound.smoothing, core::kRot), RmsOfTrace(bound.filtering, core::kRot),
      out_dir.c_str());
  return 0;
}

}  // namespace viomc::experiments
