#include "experiments/cli/estimator_cli.h"

#include "core/errors.h"

namespace viomc::experiments {

void AddEstimatorOptions(po::options_description* desc, estimators::EstimatorOptions* options) {
  estimators::EstimatorOptions::ForEach(*options, [desc](const std::string& name,
                                                         const std::string& title, auto& member) {
    po::options_description group(title + " (--" + name + ".NAME or [" + name + "] in --config)");
    AddTableOptions(&group, &member, name + ".");
    desc->add(group);
  });
}

void AddRunOptions(po::options_description* desc, RunOptions* run) { AddTableOptions(desc, run); }

void FinishEstimatorOptions(const estimators::EstimatorOptions& options, const RunOptions& run) {
  std::string why;
  if (!options.IsValid(&why)) throw core::InvalidInput("--" + why);
  if (!run.IsValid(&why)) throw core::InvalidInput("--" + why);
}

}  // namespace viomc::experiments
