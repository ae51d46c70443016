/// The files of a sweep folder derived from its checkpoints (docs/design.md sections 6, 7 and 10).
///
/// Folder layout:
///   manifest.json               the resolved configuration, preset, seeds, version, shard
///                               (manifest.h)
///   state/setting-<index>.txt   checkpoint of one setting: trials done, rows, exact sums
///                               (checkpoint.h)
///   trials.csv                  one row per setting x estimator x trial, canonical order
///   timings.csv                 the same keys with wall times (kept apart: not deterministic),
///                               then per estimator a row "all,all,E,median,..." of the medians
///   stats/<setting>.<estimator>.csv   per-frame sufficient statistics (exact integers)
///   summary.csv                 per setting and estimator; written once every trial is in
#pragma once

#include <string>
#include <vector>

#include "experiments/checkpoint.h"
#include "experiments/manifest.h"

namespace viomc::experiments {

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

/// How long one estimator took over the trials of a sweep folder. timings.csv ends with one
/// such row per estimator: setting and setting_name "all", the estimator, trial "median",
/// then the median over its trials of wall_time_s, frames and ms_per_frame (the median of each
/// trial's wall time per frame; trials that processed no frame are left out of that one).
struct EstimatorTiming {
  std::string estimator;
  int trials = 0;                ///< trials recorded (diverged ones included)
  double median_trial_s = 0.0;   ///< median wall time per trial, s (NaN without trials)
  double median_frame_ms = 0.0;  ///< median over trials of wall time per frame, ms
  double median_frames = 0.0;    ///< median frames per trial

  /// One line for a terminal, e.g. "swf: 40 trials, median 3.91 s per trial, 1.95 ms per frame".
  std::string BriefReport() const;
};

/// The per-estimator medians of every trial in `dir`, appended to its timings.csv (written by
/// WriteResultFiles just before) as the rows EstimatorTiming describes.
std::vector<EstimatorTiming> AppendTimingMedians(const std::string& dir, const Manifest& manifest);

}  // namespace viomc::experiments
