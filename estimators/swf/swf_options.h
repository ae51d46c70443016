/// Options of the sliding-window smoother (docs/design.md section 5.2).
#pragma once

#include <string>

#include "core/option_table.h"

namespace viomc::estimators::swf {

/// Robust loss of the pixel residuals (named on the command line by SwfOptions::Table()).
enum class Loss { kHuber, kCauchy, kNone };

/// Ceres' linear solver (named on the command line by SwfOptions::Table()).
enum class LinearSolver { kDenseSchur, kSparseSchur };

/// Options of `swf`; reachable as --swf.NAME and in the INI section [swf].
struct SwfOptions {
  // The defaults are the design of docs/swf.md, "Session 12: the default" (issue 16): every
  // frame a keyframe, every landmark one variable of the window and its prior for its whole
  // track, the prior's null space carried, a track ended by the gate only after two rejected
  // frames in a row. FixedLagOdometry() is the smoother before it (sessions 1-11's default).
  int window_size = 10;  ///< states in the window K (keyframes plus the newest frame), [2, 100]
  // Keyframes: the newest state stays in the window when any of these holds, else the next
  // frame replaces it (its IMU interval is merged into the next one, its sightings dropped).
  double min_keyframe_parallax_px = 0.0;  ///< mean rotation-compensated parallax to the previous
                                          ///< keyframe, px, [0, 1000]; 0 keeps every frame
  double max_keyframe_interval_s = 0.5;   ///< time since the previous keyframe, s, (0, 100]
  int min_keyframe_tracks = 20;           ///< fewer tracks shared with it than this, [0, 100000]
  // Landmarks.
  int max_landmarks = 100;  ///< landmarks in the window, [1, 100000]
  /// A landmark whose track ended (the tracker lost it, or the gate ended it) stops counting
  /// against max_landmarks at once; it keeps its sightings until its anchor leaves, in room for
  /// max_landmarks more. false: it holds its place until then.
  bool free_ended_landmarks = false;
  /// When the anchor state of a still-tracked landmark leaves the window, the landmark moves to
  /// its next sighting's state and lives on (swf.h, "Re-anchoring"); the leaving state's
  /// sighting of it is dropped. false: it is marginalized with its anchor and its track restarts.
  bool reanchor_landmarks = false;
  /// A landmark is anchored in a constant copy of its first frame's pose and stays one
  /// variable for its whole track: when a state leaves, its sightings of landmarks that live on
  /// are marginalized exactly into the prior, which then holds those landmarks as variables
  /// (marginalization.h). Needs marginalize; takes precedence over reanchor_landmarks. false:
  /// landmarks leave with their anchor state.
  bool landmarks_in_prior = true;
  /// With landmarks_in_prior: the factors marginalized into the prior are linearized at the
  /// prior's linearization point for every variable already in it (first-estimate Jacobians,
  /// marginalization.h); false: at the current values.
  bool first_estimate_jacobians = true;
  /// With first_estimate_jacobians: the landmarks in the prior are held at their first
  /// estimates too. false: only the states are; a landmark's new sightings enter the prior
  /// linearized at its current value (marginalization.h, "Landmarks at their current values").
  bool first_estimate_landmarks = false;
  /// With first_estimate_landmarks false: before the old prior enters a marginalization at
  /// its landmarks' current values, its Jacobian is moved so that it keeps along the null
  /// space of global position and yaw at that point exactly the information it had along the
  /// null space at its own point (marginalization.h, "Transporting the prior's null space"),
  /// so the prior gains none along them. false: the old prior enters with its Jacobian as is.
  bool transport_null_space = true;
  /// With landmarks_in_prior: a frame that does not become a keyframe is not dropped; after the
  /// next frame's solve its state is marginalized into the prior with its sightings and both
  /// its IMU factors (swf.h, "Non-keyframes"; marginalization.h). false: its sightings are
  /// dropped and its IMU interval merged into the next one.
  bool marginalize_non_keyframes = false;
  /// With marginalize_non_keyframes: a non-keyframe is marginalized after this many later
  /// frames' solves (1: after the next frame's), [1, 100]. Its sightings are then linearized
  /// at estimates that have seen that many more frames.
  int non_keyframe_lag = 1;
  /// With marginalize_non_keyframes: only a non-keyframe's sightings of landmarks already in
  /// the prior are marginalized; its sightings of the others are dropped (as without
  /// marginalize_non_keyframes). Those landmarks entered the prior when an old keyframe that
  /// saw them left, so their first estimates have seen the window.
  bool non_keyframe_prior_landmarks_only = false;
  int min_track_views = 3;        ///< window sightings a track needs to be triangulated, [2, 100]
  double min_parallax_deg = 3.0;  ///< two-view triangulation parallax, deg, (0, 90)
  double min_depth = 0.1;         ///< nearest accepted landmark depth, m, > 0
  double max_depth = 100.0;       ///< farthest accepted landmark depth, m, > min_depth
  Loss loss = Loss::kHuber;       ///< robust loss of the pixel residuals
  double loss_scale = 5.0;        ///< where the loss bends, in units of assumed_sigma_px, (0, 1e6]
  double gate_probability = 0.997;  ///< chi-square (2 dof) probability of the post-solve test,
                                    ///< (0, 1]; 1 disables it
  /// The gate ends a track (it gets no more sightings) once it has rejected a sighting of it in
  /// this many consecutive frames, [0, 1000]; 0: never (a rejected sighting is only removed);
  /// 1: at its first rejection (XIVO's rule, and the EKF's default). Under Gaussian pixel noise a
  /// test fails by chance with probability 1 - gate_probability, and a landmark's sightings are
  /// tested again in every frame, so a long track is often ended by one unlucky pixel; a track that
  /// switched to another point (an attribution error) fails in every frame from the switch on.
  int gate_frames_to_end_track = 2;
  // Marginalization and solver.
  bool marginalize = true;  ///< marginalize the oldest state into a linear prior; false drops it
  LinearSolver linear_solver = LinearSolver::kDenseSchur;  ///< sparse-schur needs SuiteSparse
  int max_iterations = 10;  ///< solver iterations per frame, [1, 1000]
  /// Stop when an iteration lowers the cost by less than this fraction, [1e-16, 1] (Ceres'
  /// default). Looser values save iterations but leave the window under-converged at the
  /// linearization point of the next prior (1e-3 raised the ATE threefold on the default world).
  double function_tolerance = 1e-6;
  double reintegrate_gyro_bias = 1e-3;   ///< re-integrate an IMU interval when b_g moved this far
                                         ///< from its linearization point, rad/s, > 0
  double reintegrate_accel_bias = 1e-2;  ///< likewise for b_a, m/s^2, > 0
  /// IMU factors whiten by the covariance with the bias walk inside the interval and its
  /// cross-terms with the bias residual (imu_preintegration.h, eq. preint_cov_walk); false: the
  /// deltas' white-noise covariance and the walk over the interval, uncorrelated.
  bool preintegrate_bias_walk = false;

  /// The smoother before issue 16's design became the default: keyframes by 10 px of parallax,
  /// landmarks marginalized with their anchor state (their tracks restart), 1 deg of
  /// triangulation parallax, loss scale 2, a track ended at its first gate rejection; every
  /// other field at its default. As options: --swf.min-keyframe-parallax-px 10
  /// --swf.landmarks-in-prior false --swf.first-estimate-landmarks true
  /// --swf.transport-null-space false --swf.min-parallax-deg 1 --swf.loss-scale 2
  /// --swf.gate-frames-to-end-track 1.
  static SwfOptions FixedLagOdometry();
  /// Every option's name, field, range and help (swf_options.cc).
  static const core::OptionTable<SwfOptions>& Table();
  /// True when every field is in range; otherwise says why (the message starts with the option).
  bool IsValid(std::string* why) const;
};

}  // namespace viomc::estimators::swf
