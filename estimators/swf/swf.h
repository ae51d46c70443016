/// `swf`: the sliding-window smoother on Ceres (docs/design.md section 5.2) behind the Estimator
/// interface.
///
/// pose_manifold.h and the factors' headers named below are in estimators/factors/; window.h keeps
/// the window's states, landmarks, sightings and pending tracks.
///
/// The default options (swf_options.h) make every frame a keyframe and keep the landmarks in the
/// prior ("Landmarks in the prior" below) with the prior's null space carried; the fixed-lag
/// smoother described first (landmarks anchored in window states) is
/// SwfOptions::FixedLagOdometry().
///
/// Window: up to K = window_size states, each a pose (q_sb, T_sb; pose_manifold.h) and a motion
/// block (V_sb, b_g, b_a). Every state except the newest is a keyframe. A new frame first
/// replaces the newest state if that one is not a keyframe (its IMU interval is merged into the
/// new one, its sightings are dropped), then, if the window is full, removes the oldest state,
/// then adds a state for the frame predicted by IMU preintegration, so the newest frame is
/// always estimated and Latest() is its causal estimate. A state is a keyframe when, against
/// the previous state, the mean rotation-compensated parallax of shared tracks reaches
/// min_keyframe_parallax_px, or fewer than min_keyframe_tracks tracks are shared, or
/// max_keyframe_interval_s has passed. A state that the marginalization prior constrains is
/// always kept.
///
/// Factors: IMU preintegration and bias random walk between consecutive states (imu_factor.h);
/// pixel residuals of inverse-depth landmarks anchored in the camera of their first window frame
/// (reprojection_factor.h), weighted by assumed_sigma_px under a Huber or Cauchy loss; the prior
/// (prior_factor.h), at the start the Initialize prior on the first state. Tracks seen in
/// min_track_views window frames are triangulated by the shared two-view code
/// (estimators/triangulation.h), refined by its Gauss-Newton, and enter while the window holds
/// fewer than max_landmarks landmarks (longest tracks first) and each sighting passes the gate.
///
/// Per frame: one Ceres solve (Levenberg-Marquardt started nearly as Gauss-Newton, Schur-type
/// linear solver with landmarks eliminated first, an iteration limit, one thread) from the
/// previous solution and the IMU-predicted newest state, on a problem kept between frames
/// (blocks are added and removed, never rebuilt); then each pixel residual is tested against
/// the chi-square(2) quantile of gate_probability, and a failing sighting is removed (its
/// track ended once it failed in gate_frames_to_end_track consecutive frames, by default two;
/// 1 is the first); IMU intervals whose start bias moved far from the linearization bias are
/// re-integrated; and the covariance of the newest state is the inverse of the window's
/// information matrix (the normal equations at the solution with every landmark eliminated)
/// restricted to that state.
///
/// Removing the oldest state: with marginalize, it and the landmarks anchored in it are
/// marginalized into a new linear prior over the states they touch (Schur complement, fixed
/// linearization point); without, they are dropped and the new oldest pose is held constant to
/// fix the gauge (its covariance is then relative to that pose).
///
/// Landmarks in the prior (landmarks_in_prior; marginalization.h has the math): every landmark
/// is anchored in a constant copy of its first frame's pose, so it stays one variable for its
/// whole track. When a state leaves, the prior, its IMU factor and all its sightings are
/// marginalized together with the landmarks no kept state sees; the landmarks that kept states
/// still see stay as variables of the new prior (never removed while it reads them), which then
/// couples them with the states, so the solver eliminates only the landmarks outside the prior
/// first (Solve) and the covariance treats those in it as dense variables. With
/// first_estimate_jacobians the marginalized factors are linearized at the prior's points
/// (with first_estimate_landmarks false: only the states are; the landmarks at their values).
///
/// Non-keyframes (marginalize_non_keyframes, with landmarks in the prior): a newest state that
/// is no keyframe is not replaced by the next frame. It stays in the window, with its IMU
/// factor and the next frame's (no merged interval), for non_keyframe_lag more frames' solves
/// (the window then holds up to that many states beyond K), and after the last of them it is
/// marginalized into the prior with the prior, both its IMU factors and its sightings
/// (marginalization.h, "A non-keyframe"); the states before and after it are then linked by the
/// prior alone. Keyframes are judged against the newest keyframe. With
/// non_keyframe_prior_landmarks_only its sightings of landmarks not yet in the prior are
/// dropped first. Its pending sightings (tracks not yet triangulated) leave with it.
#pragma once

#include <cstdint>
#include <memory>

#include "estimators/estimator.h"
#include "estimators/swf/swf_options.h"

namespace viomc::estimators::swf {

/// The sliding-window smoother.
class Swf final : public Estimator {
 public:
  Swf(const SensorModel& sensors, const SwfOptions& options);
  ~Swf() override;

  void Initialize(const core::NavState& x0, const core::NavCovariance& P0) override;
  void AddImu(const core::ImuSample& s) override;
  void AddFrame(const core::FeatureFrame& f) override;
  core::NavEstimate Latest() const override;
  EstimatorStats Stats() const override;

  /// States in the window now.
  int WindowStates() const;
  /// Landmarks in the window now.
  int WindowLandmarks() const;
  /// True when the window has a landmark of this track and the track still gets sightings (the
  /// gate has not ended it).
  bool LandmarkTracked(int64_t track_id) const;

  /// Benchmark hook: solves the window of the last frame again, from the values that frame's
  /// solve started from, and returns the solver iterations. The frame's gate and
  /// re-integration are not undone (the window is the one after them); the window is left at
  /// the new solution and nothing else changes.
  int SolveLastWindowAgain();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
  FrameOrder order_;  ///< which frames AddFrame takes
};

}  // namespace viomc::estimators::swf
