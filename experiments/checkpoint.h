/// Checkpoints of a sweep: state/setting-<index>.txt holds everything finished of one setting
/// (the trials done, one row per estimator and trial, the exact sums), and is the authoritative
/// copy of its results (SPEC.md section 10).
///
/// Each setting's results live in one file written atomically (temp + rename), so a setting is
/// always either at its previous or its next checkpoint and its rows, sums and trial set agree.
/// The other files of a sweep folder are derived from the checkpoints alone (result_files.h).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "experiments/exact_sums.h"

namespace viomc::experiments {

/// One trial of one estimator: its row of trials.csv plus its wall time.
struct TrialRow {
  std::string estimator;
  int trial = 0;
  double ate_se3_rmse = 0, ate_posyaw_rmse = 0, ate_none_rmse = 0;  ///< m
  double rpe_trans_rmse = 0, rpe_rot_rmse_deg = 0;                  ///< m, deg (1 s pairs)
  double scale_factor = 0;
  double nees_pose_mean = 0, nees_state_mean = 0, nees_pose_in_band = 0;
  double final_position_error_m = 0;
  long long frames = 0;
  double features_in_state_mean = 0;
  long long gating_rejections = 0;
  bool diverged = false;
  std::string diverged_reason;  ///< no commas or line breaks (replaced when set)
  double wall_time_s = 0;       ///< not deterministic: timings.csv only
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
