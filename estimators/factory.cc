#include <string>

#include "core/errors.h"
#include "estimators/batch/batch.h"
#include "estimators/ekf/ekf.h"
#include "estimators/estimator.h"
#include "estimators/estimator_options.h"
#include "estimators/swf/swf.h"

namespace viomc::estimators {

bool EstimatorOptions::IsValid(std::string* why) const {
  bool valid = true;
  ForEach(*this, [&](const std::string& name, const char*, const auto& member) {
    std::string reason;
    if (!valid || member.IsValid(&reason)) return;
    if (why) *why = name + "." + reason;
    valid = false;
  });
  return valid;
}

std::vector<std::string> EstimatorNames() { return {"ekf", "swf", "batch"}; }

std::vector<std::string> DefaultEstimatorNames() { return {"ekf", "swf"}; }

std::unique_ptr<Estimator> MakeEstimator(std::string_view name, const SensorModel& sensors,
                                         const EstimatorOptions& options) {
  std::string why;
  if (!sensors.IsValid(&why)) throw core::InvalidInput("--" + why);
  if (name == "ekf") {
    if (!options.ekf.IsValid(&why)) throw core::InvalidInput("--ekf." + why);
    return std::make_unique<ekf::Ekf>(sensors, options.ekf);
  }
  if (name == "swf") {
    if (!options.swf.IsValid(&why)) throw core::InvalidInput("--swf." + why);
    return std::make_unique<swf::Swf>(sensors, options.swf);
  }
  if (name == "batch") {
    if (!options.batch.IsValid(&why)) throw core::InvalidInput("--batch." + why);
    const char* causal = options.batch.causal == batch::Causal::kSwf ? "swf" : "ekf";
    return std::make_unique<batch::Batch>(sensors, options.batch,
                                          MakeEstimator(causal, sensors, options));
  }
  std::string valid;
  for (const std::string& n : EstimatorNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw core::InvalidInput("--estimator: unknown estimator '" + std::string(name) +
                           "' (valid: " + valid + ")");
}

}  // namespace viomc::estimators
