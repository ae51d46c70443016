/// The table of `viomc` sub-commands: one line per command, each defined in its own file.
#include "experiments/cli/command_line.h"

namespace viomc::experiments {

int RunSimulate(const std::vector<std::string>& args);
int RunExcitation(const std::vector<std::string>& args);
int RunEval(const std::vector<std::string>& args);
int RunRun(const std::vector<std::string>& args);
int RunSweepCommand(const std::vector<std::string>& args);
int RunMergeCommand(const std::vector<std::string>& args);
int RunReportCommand(const std::vector<std::string>& args);
int RunBoundCommand(const std::vector<std::string>& args);

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"simulate", "simulate the world and one trial's sensors, write a scenario folder",
       &RunSimulate},
      {"excitation", "minimum excitation of a scenario's motion (whole and sliding windows)",
       &RunExcitation},
      {"eval", "ATE, RPE and scale of an estimate TUM file against ground truth (as evo)",
       &RunEval},
      {"run", "one trial of one estimator: trajectory, per-frame states, metrics", &RunRun},
      {"sweep", "a preset's Monte-Carlo trials for every estimator: threaded, sharded, resumable",
       &RunSweepCommand},
      {"merge", "combine the shard folders of one sweep into the unsharded result",
       &RunMergeCommand},
      {"report", "a sweep's box plots, estimators side by side, findings: HTML and Markdown",
       &RunReportCommand},
      {"bound", "the Cramer-Rao bound of one setting per frame: smoothing and filtering",
       &RunBoundCommand},
  };
  return commands;
}

}  // namespace viomc::experiments
