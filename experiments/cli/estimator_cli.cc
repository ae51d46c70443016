#include "experiments/cli/estimator_cli.h"

#include "core/errors.h"

namespace viomc::experiments {

void AddEstimatorOptions(po::options_description* desc, estimators::EstimatorOptions* options) {
  auto& e = options->ekf;
  po::options_description ekf("EKF (--ekf.NAME or [ekf] in --config)");
  auto add_ekf = ekf.add_options();
  add_ekf("ekf.max-features", po::value(&e.max_features)->default_value(e.max_features),
          "features in the state");
  add_ekf("ekf.max-groups", po::value(&e.max_groups)->default_value(e.max_groups),
          "reference poses in the state");
  add_ekf("ekf.min-insert-batch", po::value(&e.min_insert_batch)->default_value(e.min_insert_batch),
          "insert features only when this many slots are free");
  add_ekf("ekf.gate-probability", po::value(&e.gate_probability)->default_value(e.gate_probability),
          "chi-square probability of the per-feature gate (1 disables it)");
  add_ekf("ekf.extrinsics-prior-std",
          po::value(&e.extrinsics_prior_std)->default_value(e.extrinsics_prior_std),
          "std of the extrinsics in the state, rad and m");
  add_ekf("ekf.min-parallax-deg", po::value(&e.min_parallax_deg)->default_value(e.min_parallax_deg),
          "parallax for two-view triangulation, deg");
  add_ekf("ekf.init-log-depth-std",
          po::value(&e.init_log_depth_std)->default_value(e.init_log_depth_std),
          "log-depth std when a subfilter starts");
  add_ekf("ekf.max-log-depth-std",
          po::value(&e.max_log_depth_std)->default_value(e.max_log_depth_std),
          "a candidate enters the state below this log-depth std");
  add_ekf("ekf.min-subfilter-updates",
          po::value(&e.min_subfilter_updates)->default_value(e.min_subfilter_updates),
          "and after this many subfilter updates");
  add_ekf("ekf.insert-log-depth-std-scale",
          po::value(&e.insert_log_depth_std_scale)->default_value(e.insert_log_depth_std_scale),
          "scale of the subfilter's log-depth std when a feature enters the state");
  add_ekf("ekf.min-depth", po::value(&e.min_depth)->default_value(e.min_depth), "m");
  add_ekf("ekf.max-depth", po::value(&e.max_depth)->default_value(e.max_depth), "m");
  desc->add(ekf);

  auto& w = options->swf;
  po::options_description swf("sliding-window smoother (--swf.NAME or [swf] in --config)");
  auto add_swf = swf.add_options();
  add_swf("swf.window-size", po::value(&w.window_size)->default_value(w.window_size),
          "states in the window K");
  add_swf(
      "swf.min-keyframe-parallax-px",
      po::value(&w.min_keyframe_parallax_px)->default_value(w.min_keyframe_parallax_px),
      "keep a frame as keyframe at this mean rotation-compensated parallax, px (0: every frame)");
  add_swf("swf.max-keyframe-interval",
          po::value(&w.max_keyframe_interval_s)->default_value(w.max_keyframe_interval_s),
          "or when this long after the previous keyframe, s");
  add_swf("swf.min-keyframe-tracks",
          po::value(&w.min_keyframe_tracks)->default_value(w.min_keyframe_tracks),
          "or when it shares fewer tracks than this with it");
  add_swf("swf.max-landmarks", po::value(&w.max_landmarks)->default_value(w.max_landmarks),
          "landmarks in the window");
  add_swf("swf.min-track-views", po::value(&w.min_track_views)->default_value(w.min_track_views),
          "window sightings before a track is triangulated");
  add_swf("swf.min-parallax-deg", po::value(&w.min_parallax_deg)->default_value(w.min_parallax_deg),
          "parallax for two-view triangulation, deg");
  add_swf("swf.min-depth", po::value(&w.min_depth)->default_value(w.min_depth), "m");
  add_swf("swf.max-depth", po::value(&w.max_depth)->default_value(w.max_depth), "m");
  add_swf("swf.loss", po::value(&w.loss)->default_value(w.loss),
          "robust loss of the pixel residuals: huber, cauchy or none");
  add_swf("swf.loss-scale", po::value(&w.loss_scale)->default_value(w.loss_scale),
          "where the loss bends, in units of the assumed pixel sigma");
  add_swf("swf.gate-probability", po::value(&w.gate_probability)->default_value(w.gate_probability),
          "chi-square probability of the post-solve test (1 disables it)");
  add_swf("swf.marginalize", po::value(&w.marginalize)->default_value(w.marginalize),
          "marginalize the oldest state into a prior (false: drop it)");
  add_swf("swf.linear-solver", po::value(&w.linear_solver)->default_value(w.linear_solver),
          "dense-schur or sparse-schur");
  add_swf("swf.max-iterations", po::value(&w.max_iterations)->default_value(w.max_iterations),
          "solver iterations per frame");
  add_swf("swf.function-tolerance",
          po::value(&w.function_tolerance)->default_value(w.function_tolerance),
          "stop when an iteration lowers the cost by less than this fraction");
  add_swf("swf.reintegrate-gyro-bias",
          po::value(&w.reintegrate_gyro_bias)->default_value(w.reintegrate_gyro_bias),
          "re-integrate an IMU interval when b_g moved this far, rad/s");
  add_swf("swf.reintegrate-accel-bias",
          po::value(&w.reintegrate_accel_bias)->default_value(w.reintegrate_accel_bias),
          "re-integrate an IMU interval when b_a moved this far, m/s^2");
  desc->add(swf);
}

void AddRunOptions(po::options_description* desc, RunOptions* run) {
  auto add = desc->add_options();
  add("prior-rotation-std",
      po::value(&run->prior_rotation_std)->default_value(run->prior_rotation_std), "rad");
  add("prior-position-std",
      po::value(&run->prior_position_std)->default_value(run->prior_position_std), "m");
  add("prior-velocity-std",
      po::value(&run->prior_velocity_std)->default_value(run->prior_velocity_std), "m/s");
  add("prior-gyro-bias-std",
      po::value(&run->prior_gyro_bias_std)->default_value(run->prior_gyro_bias_std), "rad/s");
  add("prior-accel-bias-std",
      po::value(&run->prior_accel_bias_std)->default_value(run->prior_accel_bias_std), "m/s^2");
  add("divergence-position",
      po::value(&run->divergence_position_m)->default_value(run->divergence_position_m),
      "position error that marks a trial diverged, m");
}

void FinishEstimatorOptions(const estimators::EstimatorOptions& options, const RunOptions& run) {
  std::string why;
  if (!options.IsValid(&why)) throw core::InvalidInput("--" + why);
  if (!run.IsValid(&why)) throw core::InvalidInput("--" + why);
}

}  // namespace viomc::experiments
