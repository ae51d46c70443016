/// The per-trial metrics (docs/design.md section 6), declared once.
///
/// TrialMetrics holds them and TrialMetricColumns() lists each one's name, unit, meaning and
/// field, in trials.csv column order. trials.csv, the checkpoints, the row of a failed trial,
/// summary.csv, metrics.json and `viomc report`'s data all iterate that list, so a new metric is
/// a field here, its row in the list (trial_metrics.cc) and its computation in ComputeMetrics
/// (trial_runner.cc).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace viomc::experiments {

/// Why a trial stopped early.
enum class Divergence {
  kNone,
  kNonFiniteState,
  kNonFiniteCovariance,
  kCovarianceNotPositiveDefinite,
  kPositionError,  ///< position error above RunOptions::divergence_position_m
  kException,      ///< the simulation or the estimator threw
};

/// The recorded text of a divergence (trials.csv's diverged_reason): "" for kNone, a fixed phrase
/// for the kinds without detail, "position error <detail>" (detail "E m > T m") and
/// "exception: <detail>" (detail the message).
std::string DivergenceText(Divergence kind, const std::string& detail = "");

/// The metrics of one trial of one estimator.
struct TrialMetrics {
  double ate_se3_rmse = 0, ate_posyaw_rmse = 0, ate_none_rmse = 0;  ///< m
  double rpe_trans_rmse = 0;                                        ///< m, 1 s all pairs
  double rpe_rot_rmse_deg = 0;                                      ///< deg
  double scale_factor = 0;                                          ///< rho
  double nees_pose_mean = 0, nees_state_mean = 0;                   ///< mean over frames
  double nees_pose_in_band = 0;  ///< fraction of frames inside the chi-square(6) 95% band
  double final_position_error_m = 0;
  long long frames = 0;
  double features_in_state_mean = 0;
  long long gating_rejections = 0;
  bool diverged = false;
  std::string diverged_reason;  ///< DivergenceText of the divergence; "" unless diverged
  double wall_time_s = 0;       ///< the estimator's whole run; not deterministic
  /// Mean over frames of the block NEES (evaluation/consistency.h): roll/pitch (2 dof), yaw (1),
  /// position (3), velocity (3).
  double nees_roll_pitch_mean = 0, nees_yaw_mean = 0, nees_position_mean = 0,
         nees_velocity_mean = 0;

  /// The metrics of a trial that failed before giving any: real metrics NaN, counts 0, diverged
  /// with DivergenceText(Divergence::kException, why).
  static TrialMetrics Failed(const std::string& why);
  /// Wall time per processed frame, ms (NaN without frames).
  double WallTimePerFrameMs() const;
  /// metrics.json text.
  std::string ToJson() const;
  /// One line per metric, then the wall time and any divergence, for a terminal.
  std::string BriefReport() const;
};

/// Where metrics.json lists a metric: the accuracy metrics, then the divergence, then the
/// estimator's counters, then the run's length next to its wall time.
enum class MetricGroup { kAccuracy, kEstimator, kRun };

/// One per-trial metric: a column of trials.csv and a key of metrics.json.
struct MetricColumn {
  const char* name;   ///< trials.csv column, metrics.json and report_data.json key
  const char* unit;   ///< "m", "deg", or "" (ratios, counts)
  const char* brief;  ///< a short description for people
  MetricGroup group;
  bool summarized;                   ///< summary.csv gives its distribution over trials
  double TrialMetrics::*real;        ///< the field of a real-valued metric, else nullptr
  long long TrialMetrics::*integer;  ///< the field of an integer metric, else nullptr

  bool IsInteger() const { return integer != nullptr; }
  /// The value (an integer one exactly, below 2^53).
  double Value(const TrialMetrics& m) const;
  /// Appends the value as trials.csv and checkpoints write it (core::AppendResult: a non-finite
  /// value is an empty field).
  void AppendText(const TrialMetrics& m, std::string* out) const;
  /// Sets the field from such text; throws core::InvalidInput naming `where`.
  void ParseText(std::string_view text, const std::string& where, TrialMetrics* m) const;
};

/// Every per-trial metric, in trials.csv column order.
const std::vector<MetricColumn>& TrialMetricColumns();

/// The metric and divergence fields of a row, as trials.csv and checkpoints hold them:
/// ",<metric>...,<diverged 0|1>,<diverged_reason>" (the reason with separators and line breaks
/// replaced by ';'), appended to `out`; MetricFieldsHeader() is the matching header text.
void AppendMetricFields(const TrialMetrics& m, std::string* out);
std::string MetricFieldsHeader();
/// How many fields AppendMetricFields writes.
size_t MetricFieldCount();
/// Parses MetricFieldCount() fields from fields[first]; throws core::InvalidInput naming `where`.
void ParseMetricFields(const std::vector<std::string_view>& fields, size_t first,
                       const std::string& where, TrialMetrics* m);
/// A double as core::AppendResult writes it ("" is NaN; "nan" and "inf", which older versions
/// wrote, are read too); throws core::InvalidInput naming `where`.
double ParseMetricNumber(std::string_view text, const std::string& where);

}  // namespace viomc::experiments
