/// The paper's experiments as named presets of settings (docs/design.md section 8).
///
/// Every setting carries a stable index, used as TrialKey.setting, and a stable name. The index
/// is the setting's position in the `paper` preset (noise 0-9, noise-inflated 10-19, drift 20-31,
/// attribution 32-40), whichever preset it appears in, so trial n of a setting draws the same IMU
/// and track corruptions in `paper`, in its own preset and in `quick` (for the same world). The
/// test preset `tiny` uses indices 100 and up.
#pragma once

#include <string>
#include <vector>

namespace viomc::experiments {

/// One point of a sweep: how the tracks are corrupted and what the estimator is told.
struct SweepSetting {
  int index = 0;             ///< stable, unique across presets; TrialKey.setting
  std::string name;          ///< stable, file-name safe, e.g. "noise-p0.5"
  std::string experiment;    ///< the paper's experiment it belongs to: one of ExperimentNames()
  double sigma_px = 0.0;     ///< white pixel noise std sigma_p, px
  double drift_px = 0.0;     ///< drift step std sigma_b, px/frame
  double attribution = 0.0;  ///< fraction eta of misattributed features per frame, 0..1
  double assumed_sigma_px = 1.0;  ///< the estimator's assumed pixel noise, px
};

/// A named list of settings with its defaults.
struct SweepPreset {
  std::string name;
  std::vector<SweepSetting> settings;
  int default_trials = 100;       ///< trials per setting when --trials is not given
  double default_duration_s = 0;  ///< trajectory length when --duration is not given; 0: world's
  std::string description;        ///< one line for --help and the manifest
};

/// The paper's four experiments, the values of SweepSetting::experiment: "noise",
/// "noise-inflated", "drift", "attribution".
std::vector<std::string> ExperimentNames();

/// The preset names, in the order --help lists them.
std::vector<std::string> PresetNames();

/// The preset `name`; throws core::InvalidInput("--preset: ... (valid: ...)") for an unknown one.
SweepPreset MakePreset(const std::string& name);

}  // namespace viomc::experiments
