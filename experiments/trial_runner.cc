#include "experiments/trial_runner.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "core/random.h"
#include "core/so3.h"
#include "core/time.h"
#include "core/validation.h"
#include "evaluation/chi_square.h"
#include "evaluation/consistency.h"
#include "evaluation/trajectory_metrics.h"

namespace viomc::experiments {

const core::OptionTable<RunOptions>& RunOptions::Table() {
  using core::Positive;
  using core::PositiveAtMost;
  using O = RunOptions;
  // A prior std's square is a variance of P0: above 1e154 it would overflow to inf (the largest
  // double is 1.8e308), and P0 would no longer be a covariance.
  constexpr double kMaxStd = RunOptions::kMaxPriorStd;
  static const core::OptionTable<RunOptions> table = {
      {"prior-rotation-std", &O::prior_rotation_std, PositiveAtMost(kMaxStd), "rad"},
      {"prior-position-std", &O::prior_position_std, PositiveAtMost(kMaxStd), "m"},
      {"prior-velocity-std", &O::prior_velocity_std, PositiveAtMost(kMaxStd), "m/s"},
      {"prior-gyro-bias-std", &O::prior_gyro_bias_std, PositiveAtMost(kMaxStd), "rad/s"},
      {"prior-accel-bias-std", &O::prior_accel_bias_std, PositiveAtMost(kMaxStd), "m/s^2"},
      {"divergence-position", &O::divergence_position_m, Positive(),
       "position error that marks a trial diverged, m"},
      {"start-state",
       core::Enum(&O::start_state, {"prior-draw", "truth"}),
       {},
       "where the estimators start: a draw of N(truth, prior) per trial, or the truth:"},
  };
  return table;
}

bool RunOptions::IsValid(std::string* why) const { return core::CheckOptions(Table(), *this, why); }

core::NavCovariance RunOptions::Prior() const {
  core::NavCovariance P = core::NavCovariance::Zero();
  const double stds[5] = {prior_rotation_std, prior_position_std, prior_velocity_std,
                          prior_gyro_bias_std, prior_accel_bias_std};
  for (int b = 0; b < 5; ++b) {
    P.block<3, 3>(3 * b, 3 * b) = core::Mat3::Identity() * stds[b] * stds[b];
  }
  return P;
}

estimators::SensorModel SensorsFor(const simulation::WorldOptions& world,
                                   const simulation::TrialOptions& trial, double assumed_sigma_px) {
  estimators::SensorModel s;
  s.camera = world.camera;
  s.g_bc = world.g_bc;
  s.gravity_s = world.gravity_s();
  s.imu = trial.imu;
  s.assumed_sigma_px = assumed_sigma_px;
  return s;
}

core::NavState DrawStartState(const core::NavState& truth, const core::NavCovariance& P0,
                              const simulation::TrialKey& key) {
  core::RandomStream rng(key.seed, "start_state", key.setting, key.trial);
  Eigen::Matrix<double, core::kNavDim, 1> z;
  for (int i = 0; i < core::kNavDim; ++i) z(i) = rng.Normal();
  const Eigen::Matrix<double, core::kNavDim, 1> e = P0.llt().matrixL() * z;
  core::NavState x = truth;
  x.R_sb = truth.R_sb * core::Exp(e.segment<3>(core::kRot));
  x.T_sb += e.segment<3>(core::kPos);
  x.V_sb += e.segment<3>(core::kVel);
  x.b_g += e.segment<3>(core::kBg);
  x.b_a += e.segment<3>(core::kBa);
  return x;
}

namespace {

/// Divergence::kNone when the estimate is healthy, else why it diverged (and the detail
/// DivergenceText takes).
Divergence CheckDivergence(const core::NavEstimate& e, const core::NavState& truth,
                           double max_error, std::string* detail) {
  const core::NavState& x = e.x;
  if (!(x.R_sb.allFinite() && x.T_sb.allFinite() && x.V_sb.allFinite() && x.b_g.allFinite() &&
        x.b_a.allFinite())) {
    return Divergence::kNonFiniteState;
  }
  if (!e.P.allFinite()) return Divergence::kNonFiniteCovariance;
  Eigen::LLT<core::NavCovariance> llt(0.5 * (e.P + e.P.transpose()));
  if (llt.info() != Eigen::Success) return Divergence::kCovarianceNotPositiveDefinite;
  const double error = (x.T_sb - truth.T_sb).norm();
  if (error > max_error) {
    std::ostringstream out;
    out << error << " m > " << max_error << " m";
    *detail = out.str();
    return Divergence::kPositionError;
  }
  return Divergence::kNone;
}

/// Replaces the record's causal estimates by the estimator's smoothed trajectory, if it has one,
/// with the divergence checks of that trajectory.
void JudgeSmoothed(estimators::Estimator* estimator, const std::vector<core::NavState>& truth,
                   const RunOptions& run, TrialRecord* record) {
  std::optional<std::vector<core::NavEstimate>> smoothed = estimator->Smoothed();
  if (!smoothed) return;
  record->smoothed = true;
  record->estimates.clear();
  record->truth.clear();
  for (const core::NavEstimate& e : *smoothed) {
    const core::NavState& x = truth[e.x.t_ns / core::kImuPeriodNs];
    record->estimates.push_back(e);
    record->truth.push_back(x);
    std::string detail;
    record->divergence = CheckDivergence(e, x, run.divergence_position_m, &detail);
    record->diverged = record->divergence != Divergence::kNone;
    record->diverged_reason = DivergenceText(record->divergence, detail);
    if (record->diverged) break;
  }
}

}  // namespace

TrialRecord RunTrial(const simulation::World& world, const simulation::TrialData& trial,
                     const std::string& estimator_name, const estimators::SensorModel& sensors,
                     const estimators::EstimatorOptions& options, const RunOptions& run) {
  auto estimator = estimators::MakeEstimator(estimator_name, sensors, options);
  const std::vector<core::NavState> truth = simulation::GroundTruth(world, trial.imu);
  TrialRecord record;
  record.estimates.reserve(trial.frames.size());
  record.truth.reserve(trial.frames.size());
  const auto start = std::chrono::steady_clock::now();
  const core::NavCovariance P0 = run.Prior();
  estimator->Initialize(
      run.start_state == StartState::kTruth ? truth[0] : DrawStartState(truth[0], P0, trial.key),
      P0);
  size_t frame = 0;
  const auto& samples = trial.imu.samples;
  auto feed_frames_until = [&](int64_t t_ns) {
    while (!record.diverged && frame < trial.frames.size() && trial.frames[frame].t_ns <= t_ns) {
      const core::FeatureFrame& f = trial.frames[frame];
      estimator->AddFrame(f);
      const core::NavEstimate e = estimator->Latest();
      const core::NavState& x = truth[f.t_ns / core::kImuPeriodNs];
      record.estimates.push_back(e);
      record.truth.push_back(x);
      std::string detail;
      record.divergence = CheckDivergence(e, x, run.divergence_position_m, &detail);
      record.diverged = record.divergence != Divergence::kNone;
      record.diverged_reason = DivergenceText(record.divergence, detail);
      ++frame;
    }
  };
  for (size_t k = 0; k < samples.size() && !record.diverged; ++k) {
    estimator->AddImu(samples[k]);
    feed_frames_until(samples[k].t_ns);
  }
  feed_frames_until(std::numeric_limits<int64_t>::max());
  if (!record.diverged) JudgeSmoothed(estimator.get(), truth, run, &record);
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record.stats = estimator->Stats();
  return record;
}

TrialMetrics ComputeMetrics(const TrialRecord& record) {
  TrialMetrics m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.diverged = record.diverged;
  m.diverged_reason = record.diverged_reason;
  m.features_in_state_mean = record.stats.FeaturesInStateMean();
  m.gating_rejections = record.stats.gating_rejections;
  m.wall_time_s = record.wall_time_s;
  m.frames = static_cast<long long>(record.estimates.size());
  std::vector<core::StampedPose> reference, estimate;
  for (size_t i = 0; i < record.estimates.size(); ++i) {
    const double t = core::ToSeconds(record.truth[i].t_ns);
    reference.push_back({t, {record.truth[i].R_sb, record.truth[i].T_sb}});
    estimate.push_back({t, {record.estimates[i].x.R_sb, record.estimates[i].x.T_sb}});
  }
  m.ate_se3_rmse = m.ate_posyaw_rmse = m.ate_none_rmse = m.rpe_trans_rmse = m.rpe_rot_rmse_deg =
      m.scale_factor = m.nees_pose_mean = m.nees_state_mean = m.nees_pose_in_band = nan;
  m.nees_roll_pitch_mean = m.nees_yaw_mean = m.nees_position_mean = m.nees_velocity_mean = nan;
  if (record.estimates.size() < 3) return m;
  // A scenario folder without ground truth (simulation/scenario_folder.h): no metric at all.
  for (const core::NavState& x : record.truth) {
    if (!x.T_sb.allFinite() || !x.R_sb.allFinite()) {
      m.final_position_error_m = nan;
      return m;
    }
  }
  m.final_position_error_m = (record.estimates.back().x.T_sb - record.truth.back().T_sb).norm();
  const bool finite =
      record.divergence == Divergence::kNone || record.divergence == Divergence::kPositionError;
  if (finite) {
    evaluation::EvaluationOptions options;
    options.alignment.mode = evaluation::AlignmentMode::kSe3;
    const auto se3 = evaluation::EvaluateTrajectory(reference, estimate, options);
    m.ate_se3_rmse = se3.ate.translation.rmse;
    m.rpe_trans_rmse = se3.rpe.translation.rmse;
    m.rpe_rot_rmse_deg = se3.rpe.rotation_deg.rmse;
    m.scale_factor = se3.scale_factor;
    options.alignment.mode = evaluation::AlignmentMode::kPosYaw;
    m.ate_posyaw_rmse =
        evaluation::EvaluateTrajectory(reference, estimate, options).ate.translation.rmse;
    options.alignment.mode = evaluation::AlignmentMode::kNone;
    m.ate_none_rmse =
        evaluation::EvaluateTrajectory(reference, estimate, options).ate.translation.rmse;
  }
  const evaluation::ChiSquareBand band{evaluation::ChiSquareQuantile(0.025, 6),
                                       evaluation::ChiSquareQuantile(0.975, 6)};
  double sum_pose = 0, sum_state = 0;
  size_t n = 0, inside = 0;
  // The block NEES, each averaged over the frames where it is finite.
  double block_sum[4] = {0, 0, 0, 0};
  size_t block_n[4] = {0, 0, 0, 0};
  double TrialMetrics::*block_mean[4] = {
      &TrialMetrics::nees_roll_pitch_mean, &TrialMetrics::nees_yaw_mean,
      &TrialMetrics::nees_position_mean, &TrialMetrics::nees_velocity_mean};
  for (size_t i = 0; i < record.estimates.size(); ++i) {
    const evaluation::Nees nees = evaluation::ComputeNees(record.truth[i], record.estimates[i]);
    const double blocks[4] = {nees.roll_pitch, nees.yaw, nees.position, nees.velocity};
    for (int b = 0; b < 4; ++b) {
      if (!std::isfinite(blocks[b])) continue;
      block_sum[b] += blocks[b];
      ++block_n[b];
    }
    if (!std::isfinite(nees.pose) || !std::isfinite(nees.state)) continue;
    sum_pose += nees.pose;
    sum_state += nees.state;
    inside += nees.pose >= band.lower && nees.pose <= band.upper;
    ++n;
  }
  for (int b = 0; b < 4; ++b) {
    if (block_n[b]) m.*block_mean[b] = block_sum[b] / block_n[b];
  }
  if (n) {
    m.nees_pose_mean = sum_pose / n;
    m.nees_state_mean = sum_state / n;
    m.nees_pose_in_band = static_cast<double>(inside) / n;
  }
  return m;
}

}  // namespace viomc::experiments
