/// One Monte-Carlo trial: feed a trial's sensor data to an estimator, record its causal estimate
/// at every frame, and measure it against the ground truth (docs/design.md sections 5 and 6).
#pragma once

#include <string>
#include <vector>

#include "core/option_table.h"
#include "core/types.h"
#include "estimators/estimator.h"
#include "estimators/estimator_options.h"
#include "experiments/trial_metrics.h"
#include "simulation/scenario.h"

namespace viomc::experiments {

/// Where the estimators of a trial start.
enum class StartState {
  kPriorDraw,  ///< x0 ~ N(truth, P0), drawn once per trial (DrawStartState)
  kTruth,      ///< the true state (the NEES is then biased low along unobservable directions)
};

/// How a trial is run and judged.
struct RunOptions {
  /// The largest prior std accepted: its square (1e308) is still a finite variance.
  static constexpr double kMaxPriorStd = 1e154;
  // Prior standard deviations of the start state.
  double prior_rotation_std = 1e-3;      ///< rad, (0, kMaxPriorStd]
  double prior_position_std = 1e-3;      ///< m, (0, kMaxPriorStd]
  double prior_velocity_std = 1e-3;      ///< m/s, (0, kMaxPriorStd]
  double prior_gyro_bias_std = 1e-4;     ///< rad/s, (0, kMaxPriorStd]
  double prior_accel_bias_std = 1e-3;    ///< m/s^2, (0, kMaxPriorStd]
  double divergence_position_m = 100.0;  ///< position error that marks divergence, m, > 0
  StartState start_state = StartState::kPriorDraw;  ///< where every estimator of a trial starts

  /// The command-line options' names, fields, ranges and help (trial_runner.cc).
  static const core::OptionTable<RunOptions>& Table();
  /// True when every field is in range; otherwise says why.
  bool IsValid(std::string* why) const;
  /// The diagonal prior covariance.
  core::NavCovariance Prior() const;
};

/// What one trial of one estimator gave: per-frame estimates and truth, and its counters. For an
/// estimator with a Smoothed() trajectory the estimates are that trajectory.
struct TrialRecord {
  std::vector<core::NavEstimate> estimates;  ///< one per processed frame
  std::vector<core::NavState> truth;         ///< the ground truth at the same frames
  estimators::EstimatorStats stats;
  Divergence divergence = Divergence::kNone;
  bool diverged = false;        ///< divergence != Divergence::kNone
  std::string diverged_reason;  ///< DivergenceText of the divergence; "" unless diverged
  double wall_time_s = 0.0;     ///< the estimator's whole run
  bool smoothed = false;        ///< estimates are the estimator's Smoothed() trajectory, not causal
};

/// The start state of a trial: truth with its error e ~ N(0, P0) in the error-state order,
/// R_sb Exp(e_theta), T_sb + e_T, V_sb + e_V, b_g + e_bg, b_a + e_ba, e = chol(P0) z, z from the
/// stream "start_state" of (key.seed, key.setting, key.trial) (docs/design.md section 2.5).
/// StateError(truth, x0) is then the NEES error of a consistent start (e = -d exactly).
core::NavState DrawStartState(const core::NavState& truth, const core::NavCovariance& P0,
                              const simulation::TrialKey& key);

/// Runs `estimator_name` on the trial, started at DrawStartState(truth, run.Prior(), trial.key)
/// (or at the truth, run.start_state), the same x0 for every estimator of the trial. A diverging
/// estimator stops the trial early and is recorded (never thrown): non-finite state, covariance not
/// positive definite, or position error above the threshold. Throws core::InvalidInput for an
/// unknown estimator or invalid options.
TrialRecord RunTrial(const simulation::World& world, const simulation::TrialData& trial,
                     const std::string& estimator_name, const estimators::SensorModel& sensors,
                     const estimators::EstimatorOptions& options, const RunOptions& run);

/// The sensor model the estimators are told for this world and trial options.
estimators::SensorModel SensorsFor(const simulation::WorldOptions& world,
                                   const simulation::TrialOptions& trial, double assumed_sigma_px);

/// Computes the metrics of a trial record (NaN where a diverged record has too few frames, and
/// every accuracy and NEES metric NaN when the truth is unknown: a scenario without ground truth).
TrialMetrics ComputeMetrics(const TrialRecord& record);

}  // namespace viomc::experiments
