/// `viomc excitation`: the minimum excitation of any scenario folder's ground truth.
#include <iostream>

#include "core/validation.h"
#include "evaluation/excitation.h"
#include "experiments/cli/command_line.h"
#include "simulation/scenario_io.h"

namespace viomc::experiments {

int RunExcitation(const std::vector<std::string>& args) {
  std::string scenario;
  double window_s = 2.0, hop_s = 1.0;
  bool json = false;
  po::options_description desc("viomc excitation");
  auto add = desc.add_options();
  add("scenario", po::value(&scenario), "scenario folder (reads groundtruth.csv)");
  add("window", po::value(&window_s)->default_value(window_s), "sliding window length, s");
  add("hop", po::value(&hop_s)->default_value(hop_s), "spacing of the windows' starts, s");
  add("json", po::bool_switch(&json), "print excitation.json's content instead of the table");
  po::variables_map vm;
  if (!ParseCommandLine(args, "usage: viomc excitation --scenario DIR [--window SEC --hop SEC]",
                        desc, &vm)) {
    return 0;
  }
  Require(!scenario.empty(), "scenario", "is required");
  Require(window_s > 0.0, "window", "must be > 0");
  Require(hop_s > 0.0, "hop", "must be > 0");
  std::string why;
  if (!core::CheckRange("window", window_s, 0.0, 1e6, &why) ||
      !core::CheckRange("hop", hop_s, 0.0, 1e6, &why)) {
    throw core::InvalidInput("--" + why);
  }
  const std::string path = scenario + "/groundtruth.csv";
  const auto truth = simulation::ReadGroundTruthCsv(path);
  evaluation::ExcitationSignals signals;
  try {
    signals = evaluation::SignalsFromGroundTruth(truth);
  } catch (const core::InvalidInput& e) {
    throw core::InvalidInput(path + ": " + e.what());
  }
  const evaluation::ExcitationReport report =
      evaluation::AnalyzeExcitation(signals, window_s, hop_s);
  std::cout << (json ? report.ToJson() : report.BriefReport());
  return 0;
}

}  // namespace viomc::experiments
