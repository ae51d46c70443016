#include "estimators/swf/swf_options.h"

#include "estimators/landmark_options.h"
#include "estimators/track_gate.h"

namespace viomc::estimators::swf {

const core::OptionTable<SwfOptions>& SwfOptions::Table() {
  using core::InRange;
  using core::Positive;
  using O = SwfOptions;
  static const core::OptionTable<SwfOptions> table = [] {
    core::OptionTable<SwfOptions> rows = {
        {"window-size", &O::window_size, InRange(2, 100), "states in the window K"},
        {"min-keyframe-parallax-px", &O::min_keyframe_parallax_px, InRange(0, 1000),
         "keep a frame as keyframe at this mean rotation-compensated parallax, px (0: every "
         "frame)"},
        {"max-keyframe-interval", &O::max_keyframe_interval_s, InRange(1e-6, 100),
         "or when this long after the previous keyframe, s"},
        {"min-keyframe-tracks", &O::min_keyframe_tracks, InRange(0, 100000),
         "or when it shares fewer tracks than this with it"},
        {"max-landmarks", &O::max_landmarks, InRange(1, 100000), "landmarks in the window"},
        {"free-ended-landmarks",
         &O::free_ended_landmarks,
         {},
         "landmarks of ended tracks stop counting against max-landmarks at once"},
        {"reanchor-landmarks",
         &O::reanchor_landmarks,
         {},
         "a tracked landmark outlives its anchor (moved to its next sighting's state)"},
        {"landmarks-in-prior",
         &O::landmarks_in_prior,
         {},
         "a landmark stays one variable for its whole track; what leaving states saw of it is "
         "marginalized into the prior, which keeps it as a variable"},
        {"first-estimate-jacobians",
         &O::first_estimate_jacobians,
         {},
         "with landmarks-in-prior: linearize what enters the prior at its first estimates"},
        {"first-estimate-landmarks",
         &O::first_estimate_landmarks,
         {},
         "with first-estimate-jacobians: the landmarks too (false: the states only)"},
        {"transport-null-space",
         &O::transport_null_space,
         {},
         "with first-estimate-landmarks false: the old prior keeps its information along global "
         "position and yaw when its landmarks move (false: it gains some)"},
        {"marginalize-non-keyframes",
         &O::marginalize_non_keyframes,
         {},
         "with landmarks-in-prior: a non-keyframe's state is marginalized into the prior with "
         "its sightings (false: its sightings are dropped)"},
        {"non-keyframe-lag", &O::non_keyframe_lag, InRange(1, 100),
         "with marginalize-non-keyframes: marginalize a non-keyframe after this many later "
         "frames"},
        {"non-keyframe-prior-landmarks-only",
         &O::non_keyframe_prior_landmarks_only,
         {},
         "with marginalize-non-keyframes: marginalize only its sightings of landmarks already "
         "in the prior (drop the others)"},
        {"min-track-views", &O::min_track_views, InRange(2, 100),
         "window sightings before a track is triangulated"},
    };
    AppendLandmarkOptions(&rows);
    const core::OptionTable<SwfOptions> rest = {
        {"gate-probability", &O::gate_probability, InRange(1e-9, 1.0),
         "chi-square probability of the post-solve test (1 disables it)"},
        GateFramesToEndTrackOption<O>(),
        {"marginalize",
         &O::marginalize,
         {},
         "marginalize the oldest state into a prior (false: drop it)"},
        {"linear-solver", core::Enum(&O::linear_solver, {"dense-schur", "sparse-schur"}), {}, ""},
        {"max-iterations", &O::max_iterations, InRange(1, 1000), "solver iterations per frame"},
        {"function-tolerance", &O::function_tolerance, InRange(1e-16, 1.0),
         "stop when an iteration lowers the cost by less than this fraction"},
        {"reintegrate-gyro-bias", &O::reintegrate_gyro_bias, Positive(),
         "re-integrate an IMU interval when b_g moved this far, rad/s"},
        {"reintegrate-accel-bias", &O::reintegrate_accel_bias, Positive(),
         "re-integrate an IMU interval when b_a moved this far, m/s^2"},
        {"preintegrate-bias-walk",
         &O::preintegrate_bias_walk,
         {},
         "IMU factors with the bias walk inside the interval and its cross-terms"},
    };
    rows.insert(rows.end(), rest.begin(), rest.end());
    return rows;
  }();
  return table;
}

SwfOptions SwfOptions::FixedLagOdometry() {
  SwfOptions o;
  o.min_keyframe_parallax_px = 10.0;
  o.landmarks_in_prior = false;
  o.first_estimate_landmarks = true;
  o.transport_null_space = false;
  o.min_parallax_deg = 1.0;
  o.loss_scale = 2.0;
  o.gate_frames_to_end_track = 1;
  return o;
}

bool SwfOptions::IsValid(std::string* why) const {
  if (!core::CheckOptions(Table(), *this, why)) return false;
  if (landmarks_in_prior && !marginalize) {
    if (why) *why = "landmarks-in-prior needs marginalize true";
    return false;
  }
  if (marginalize_non_keyframes && !landmarks_in_prior) {
    if (why) *why = "marginalize-non-keyframes needs landmarks-in-prior true";
    return false;
  }
  if (transport_null_space &&
      !(landmarks_in_prior && first_estimate_jacobians && !first_estimate_landmarks)) {
    if (why) {
      *why =
          "transport-null-space needs landmarks-in-prior true, first-estimate-jacobians true "
          "and first-estimate-landmarks false";
    }
    return false;
  }
  return CheckDepthRange(min_depth, max_depth, why);
}

}  // namespace viomc::estimators::swf
