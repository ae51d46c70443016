/// Checkpoints of a sweep: state/setting-<index>.txt holds everything finished of one setting
/// (the trials done, one row per estimator and trial, the exact sums), and is the authoritative
/// copy of its results (docs/design.md section 10).
///
/// Each setting's results live in one file written atomically (temp + rename), so a setting is
/// always either at its previous or its next checkpoint and its rows, sums and trial set agree.
/// The other files of a sweep folder are derived from the checkpoints alone (result_files.h).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "experiments/exact_sums.h"
#include "experiments/trial_metrics.h"

namespace viomc::experiments {

/// One trial of one estimator: its row of trials.csv plus its wall time.
struct TrialRow {
  std::string estimator;
  int trial = 0;
  TrialMetrics metrics;  ///< its wall_time_s is not deterministic: timings.csv only
};

/// Everything finished of one setting: the unit of checkpointing and merging.
struct SettingResults {
  int setting_index = 0;
  std::vector<std::string> estimators;  ///< the sweep's, in order; sums[i] belongs to [i]
  std::set<int> trials_done;            ///< trials whose every estimator is in
  std::vector<TrialRow> rows;           ///< any order (sorted when written)
  std::vector<ExactSums> sums;          ///< one per estimator

  /// Adds another part of the same setting; throws core::InvalidInput naming a trial in both.
  void Merge(const SettingResults& other, const std::string& where);
};

/// Checkpoint text of a setting, and back (throws core::InvalidInput naming `where`).
std::string SerializeSettingResults(const SettingResults& results);
SettingResults ParseSettingResults(const std::string& text, const std::string& where);

/// The checkpoint's path of a setting inside a sweep folder.
std::string SettingStatePath(const std::string& dir, int setting_index);

/// Loads the checkpoint of a setting, or an empty one (no trials) when there is none.
SettingResults LoadSettingResults(const std::string& dir, int setting_index,
                                  const std::vector<std::string>& estimators);

/// The position of `name` in `estimators`; throws core::InvalidInput naming `where` if absent.
int EstimatorPosition(const std::vector<std::string>& estimators, const std::string& name,
                      const std::string& where);

}  // namespace viomc::experiments
