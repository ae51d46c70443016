/// `batch`: the full-batch smoother (docs/batch.md), the reference of what the data of a whole
/// trial allow, behind the Estimator interface.
///
/// Causal pass: an `ekf` or `swf` (BatchOptions::causal) runs inside on every call; Latest() is
/// its estimate, so `batch` is causal until the end of the trial. The frames, the IMU samples
/// and the causal estimate after each frame are kept.
///
/// Smoothed(), once at the end: the TrajectoryProblem (trajectory_problem.h) with a state per
/// frame at its causal estimate, IMU factors preintegrated about the causal biases, the start
/// prior, and a point per track with at least min_track_views sightings, triangulated from the
/// causal poses (the shared two-view code and its Gauss-Newton refinement; a track that fails
/// is left out), is solved by Ceres' Levenberg-Marquardt without marginalization. Each frame's
/// covariance is its marginal under the Gauss-Newton information at the solution
/// (time_ordered_marginals.h).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "estimators/batch/batch_options.h"
#include "estimators/estimator.h"

namespace viomc::estimators::batch {

/// What the last Smoothed() did.
struct BatchSolveInfo {
  int states = 0;
  int points = 0;
  int tracks_left_out = 0;  ///< tracks with enough sightings that could not be triangulated
  int sightings = 0;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double solve_time_s = 0.0;       ///< wall time of the Ceres solve
  double covariance_time_s = 0.0;  ///< wall time of the marginals
  int max_front = 0;               ///< largest live dimension of the elimination
  bool covariance_ok = false;
};

/// The full-batch smoother.
class Batch final : public Estimator {
 public:
  /// causal: the causal pass (made by the factory from BatchOptions::causal).
  Batch(const SensorModel& sensors, const BatchOptions& options, std::unique_ptr<Estimator> causal);
  ~Batch() override;

  void Initialize(const core::NavState& x0, const core::NavCovariance& P0) override;
  void AddImu(const core::ImuSample& s) override;
  void AddFrame(const core::FeatureFrame& f) override;
  core::NavEstimate Latest() const override;
  EstimatorStats Stats() const override;
  /// The batch solution of every taken frame with its marginal covariance (computed on the
  /// first call after the last frame; later calls return it again).
  std::optional<std::vector<core::NavEstimate>> Smoothed() override;

  const BatchSolveInfo& solve_info() const { return info_; }

 private:
  void Solve();

  SensorModel sensors_;
  BatchOptions options_;
  std::unique_ptr<Estimator> causal_;
  FrameOrder order_;
  core::NavState x0_;
  core::NavCovariance P0_ = core::NavCovariance::Identity();
  std::vector<core::ImuSample> imu_;
  std::vector<core::FeatureFrame> frames_;
  std::vector<core::NavEstimate> causal_estimates_;  ///< after each taken frame
  std::optional<std::vector<core::NavEstimate>> smoothed_;
  BatchSolveInfo info_;
};

}  // namespace viomc::estimators::batch
