/// Options of the XIVO-style EKF (docs/design.md section 5.1); defaults are the paper's
/// configuration.
#pragma once

#include <string>

#include "core/option_table.h"

namespace viomc::estimators::ekf {

/// How a feature enters the state (docs/ekf.md).
enum class Insertion {
  /// From its sightings at poses in the state (the current pose and the clones): a Gauss-Newton
  /// estimate, then the initializing update that gives it its covariance and cross-covariance
  /// with the state, after a chi-square check (OpenVINS' delayed initialization).
  kJoint,
  /// XIVO-style: the current pixel's bearing and the subfilter's log depth, uncorrelated with
  /// the state.
  kSubfilter,
};

/// Which qualified candidates take the free slots first.
enum class CandidateOrder {
  kOldest,     ///< the longest-tracked (earliest first view), ties by track id
  kConfident,  ///< the smallest subfilter log-depth std (the XIVO-style order; the default since
               ///< session 9, docs/ekf.md "The candidate order")
};

/// Options of `ekf`; reachable as --ekf.NAME and in the INI section [ekf].
struct EkfOptions {
  int max_features = 60;               ///< features in the state, [1, 500]
  int max_groups = 12;                 ///< reference poses in the state, [1, 200]
  int min_insert_batch = 4;            ///< insert new features only when this many slots are free
                                       ///< (or the state holds none), [1, max_features]
  double gate_probability = 0.997;     ///< chi-square (2 dof) probability of the per-feature gate,
                                       ///< (0, 1); 1 disables gating
  /// The gate ends a feature's track (the feature leaves the state and the track is never
  /// inserted again) once it has rejected its measurement in this many consecutive frames,
  /// [0, 1000]; 0: never (a rejected measurement is only left out of that frame's update).
  /// 1: at its first rejection, as XIVO does (the paper: misattributions "cut track lifetime").
  int gate_frames_to_end_track = 1;
  double extrinsics_prior_std = 1e-5;  ///< std of g_bc in the state, rad and m, (0, 1]
  // Feature initialization outside the state (triangulation + per-feature subfilter).
  double min_parallax_deg = 1.0;    ///< two-view triangulation needs this parallax, deg, (0, 90)
  double init_log_depth_std = 0.5;  ///< std of log depth when a subfilter starts, (0, 10]
  double max_log_depth_std = 0.15;  ///< a candidate qualifies below this log-depth std, (0, 10]
  int min_subfilter_updates = 2;    ///< and after this many subfilter updates, [0, 1000]
  /// A feature enters the state with the bearing of this frame's measurement (pixel noise only)
  /// and the subfilter's log depth, its std scaled by this factor: the subfilter held the past
  /// poses fixed, so its depth errors are correlated with the state's, [1, 100].
  double insert_log_depth_std_scale = 1.0;
  double min_depth = 0.1;    ///< features nearer than this are not initialized, m, > 0
  double max_depth = 100.0;  ///< nor farther than this, m, > min_depth
  Insertion insertion = Insertion::kJoint;                   ///< how a feature enters the state
  CandidateOrder candidate_order = CandidateOrder::kConfident;  ///< who gets the free slots first
  /// Joint insertion: body poses of this many past frames stay cloned in the state (one every
  /// clone_stride frames), so sightings there can enter the initializing update, [1, 100].
  int clone_window = 6;
  int clone_stride = 3;  ///< frames between two clones, [1, 100]
  /// Subfilter insertion: the log-depth variance taken from the first view to the current one
  /// through d log z_c / d log z_0 (about z_0 / z_c); false uses it unchanged (as before).
  bool subfilter_depth_transfer = false;
  /// First-estimate Jacobians (docs/ekf.md): the propagation's rotation columns, the update's and
  /// the joint insertion's pose Jacobians at each pose's first estimate (before any correction),
  /// residuals at the current estimate, so that no update informs global yaw; false evaluates
  /// every Jacobian at the current estimate (as before).
  bool first_estimate_jacobians = false;

  /// Every option's name, field, range and help (ekf_options.cc).
  static const core::OptionTable<EkfOptions>& Table();
  /// True when every field is in range; otherwise says why (the message starts with the option).
  bool IsValid(std::string* why) const;
};

}  // namespace viomc::estimators::ekf
