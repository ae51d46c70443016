/// The sweep result store: what a sweep folder holds, how partial results are checkpointed, and
/// how shards merge (SPEC.md sections 6, 7 and 10).
///
/// Folder layout:
///   manifest.json               the resolved configuration, preset, seeds, version, shard
///   state/setting-<index>.txt   checkpoint of one setting: trials done, rows, exact sums
///   trials.csv                  one row per setting x estimator x trial, canonical order
///   timings.csv                 the same keys with wall times (kept apart: not deterministic),
///                               then per estimator a row "all,all,E,median,..." of the medians
///   stats/<setting>.<estimator>.csv   per-frame sufficient statistics (exact integers)
///   summary.csv                 per setting and estimator; written once every trial is in
///
/// Exact accumulation. Per-frame sums over trials are kept as 128-bit integers counting units of
/// 2^-72 (kFixedFractionBits): every term x is rounded once, alone, to round(x 2^72), so the sum
/// of a set of trials is the same integer in whatever order or grouping it is added (threads,
/// shards, resume). The resolution 2e-22 keeps ~10 significant digits of a 1e-12 term (squared
/// rotation errors of 1e-6 rad). Terms are clamped to |x| <= 2^32 = 4.3e9 (position errors stop
/// near the 100 m divergence threshold, so e e^T of a healthy frame is far below; a diverging
/// frame's clamped terms still mark it as huge; NEES above 4.3e9 is clamped too), which leaves
/// 2^23 = 8e6 trials of headroom below 2^127. A frame whose
/// error vector is not finite is left out of the error sums (its count is not incremented); a
/// frame whose NEES is not finite is left out of the NEES sums (their own count).
///
/// Checkpoints. Each setting's results live in one file written atomically (temp + rename), so
/// a setting is always either at its previous or its next checkpoint and its rows, sums and
/// trial set agree. The other files are derived from the checkpoints alone.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "evaluation/consistency.h"
#include "experiments/sweep_presets.h"

namespace viomc::experiments {

/// A fixed-point number: an integer count of 2^-kFixedFractionBits.
using Fixed = __int128;
constexpr int kFixedFractionBits = 72;
/// Largest |term| accumulated; larger terms are clamped to it.
constexpr double kFixedTermLimit = 4294967296.0;  // 2^32

/// round(x 2^72) of x clamped to [-2^32, 2^32]; x must be finite.
Fixed ToFixed(double x);
/// The nearest double of f 2^-72.
double FromFixed(Fixed f);
/// Decimal text of f, and back (throws core::InvalidInput naming `where`).
std::string FixedToText(Fixed f);
Fixed FixedFromText(const std::string& text, const std::string& where);

/// Exact sums of one frame over the trials that reached it.
struct FrameSums {
  int64_t error_count = 0;          ///< trials with a finite error at this frame
  std::array<Fixed, 45> sum_eeT{};  ///< upper triangle of sum e e^T, row by row
  int64_t nees_count = 0;           ///< trials with a finite NEES (pose and state) here
  Fixed sum_nees_pose = 0;
  Fixed sum_nees_state = 0;
};

/// Per-frame exact sums of one setting and estimator (mergeable by integer addition).
struct ExactSums {
  std::vector<FrameSums> frames;

  /// The contribution of one trial: its per-frame errors and NEES (same length).
  static ExactSums OfTrial(const std::vector<evaluation::Vec9>& errors,
                           const std::vector<evaluation::Nees>& nees);
  /// Adds another set of sums frame by frame (the longer length wins).
  void Add(const ExactSums& other);
  /// The same sums as doubles, for sample covariances.
  evaluation::ErrorMomentSums ToErrorMoments() const;
  /// The NEES sums as doubles, for average NEES.
  evaluation::NeesSums ToNeesSums() const;
  bool operator==(const ExactSums& other) const;
};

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

/// The manifest of a sweep folder.
struct Manifest {
  std::string program_version;
  std::string git_commit;  ///< "" when unknown
  std::string preset;
  /// Every option that can change a result, by its command-line name, as canonical text.
  std::map<std::string, std::string> configuration;
  std::vector<SweepSetting> settings;
  std::vector<std::string> estimators;
  int trials = 0;
  uint64_t seed = 0, world_seed = 0;
  int shard = 0, num_shards = 1;

  /// manifest.json text (deterministic).
  std::string ToJson() const;
  /// Parses manifest.json text; throws core::InvalidInput naming `where`.
  static Manifest FromJson(const std::string& text, const std::string& where);
};

/// "" when both configurations agree, else the first differing option, e.g.
/// "--duration is 4 there, 5 here".
std::string ConfigurationDifference(const std::map<std::string, std::string>& there,
                                    const std::map<std::string, std::string>& here);

/// Paths inside a sweep folder.
std::string ManifestPath(const std::string& dir);
std::string SettingStatePath(const std::string& dir, int setting_index);

/// Per setting and estimator: the distribution statistics of the summary.
struct SettingSummary {
  std::string setting_name, estimator;
  int trials = 0, diverged = 0;
  double ate_mean = 0, nees_pose_mean = 0, cov_norm_mean_sample = 0;
  double tail_fraction = 0, tail_lower = 0, tail_upper = 0;

  /// One line for a terminal.
  std::string BriefReport() const;
};

/// Writes trials.csv, timings.csv and stats/ from the checkpoints in `dir` of every setting of
/// the manifest (a setting with no checkpoint contributes nothing), and summary.csv when
/// `complete`; returns the summaries (empty unless complete). Reads one setting at a time.
std::vector<SettingSummary> WriteResultFiles(const std::string& dir, const Manifest& manifest,
                                             bool complete);

/// Loads the checkpoint of a setting, or an empty one (no trials) when there is none.
SettingResults LoadSettingResults(const std::string& dir, int setting_index,
                                  const std::vector<std::string>& estimators);

}  // namespace viomc::experiments
