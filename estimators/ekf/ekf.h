/// `ekf`: the XIVO-style EKF (docs/design.md section 5.1) behind the Estimator interface.
///
/// State: IMU (R_sb, T_sb, V_sb, b_g, b_a), extrinsics g_bc (prior std 1e-5: effectively known),
/// reference groups and up to max_features features in group coordinates (ekf_state.h).
/// Per IMU sample: exact nominal integration and exact discrete error transition
/// (ekf_propagator.h); only the 15 IMU rows/columns change, and the cross-covariance P_IX is
/// brought up to date lazily, once per frame, by the product of the transitions since then.
/// Per frame: one update with every in-state feature (each gated by its own 2-dof Mahalanobis
/// test; a rejected measurement ends its track); features whose tracks ended leave the state,
/// empty groups with them; then tracks outside the state feed the initializer, and free slots
/// are filled with qualified candidates (EkfOptions::candidate_order), attached to a group cloned
/// at this frame: by default jointly (their sightings at poses in the state, the current one and
/// a window of clones, give mean, covariance and cross-covariance), or XIVO-style
/// (EkfOptions::insertion, docs/ekf.md).
/// Not copied from XIVO: the reference-group translation Jacobian goes into the translation
/// columns, gravity is known (no R_sg), and process noise is discretized with dt.
#pragma once

#include <memory>

#include "estimators/ekf/ekf_options.h"
#include "estimators/ekf/ekf_propagator.h"
#include "estimators/ekf/ekf_state.h"
#include "estimators/ekf/feature_initializer.h"
#include "estimators/estimator.h"

namespace viomc::estimators::ekf {

/// A feature as it entered the state (diagnostics: the insertion's log-depth NEES, docs/ekf.md).
struct InsertedFeature {
  int64_t track_id = 0;
  int64_t anchor_t_ns = 0;     ///< time of its group's pose
  double log_depth = 0.0;      ///< log z in its group's camera, the state's value on entry
  double log_depth_var = 0.0;  ///< its variance in P on entry
};

/// The XIVO-style EKF.
class Ekf final : public Estimator {
 public:
  Ekf(const SensorModel& sensors, const EkfOptions& options);

  void Initialize(const core::NavState& x0, const core::NavCovariance& P0) override;
  void AddImu(const core::ImuSample& s) override;
  void AddFrame(const core::FeatureFrame& f) override;
  core::NavEstimate Latest() const override;
  EstimatorStats Stats() const override { return stats_; }

  /// The full state, for tests and diagnostics.
  const EkfState& state() const { return state_; }
  /// Every feature that entered the state, in order.
  const std::vector<InsertedFeature>& inserted() const { return inserted_; }

 private:
  void PropagateTo(int64_t t_ns);
  void FlushCovariance();
  void Update(const core::FeatureFrame& f);
  void InsertFeatures(const core::FeatureFrame& f);
  void InsertSubfilter(const core::FeatureFrame& f, const std::vector<int64_t>& ready);
  void InsertJoint(const core::FeatureFrame& f, const std::vector<int64_t>& ready, int free);
  void UpdateCloneWindow();
  /// Appends the state's feature j to inserted_.
  void RecordInsertion(size_t j);
  /// chi2_dof(gate_probability), cached per dof.
  double GateQuantile(int dof);

  SensorModel sensors_;
  EkfOptions options_;
  EkfState state_;
  FeatureInitializer initializer_;
  Mat15 Phi_pending_ = Mat15::Identity();  ///< transitions since P_IX was last updated
  bool has_sample_ = false;
  core::ImuSample last_sample_;
  int64_t frame_count_ = 0;
  int64_t next_group_id_ = 0;
  FrameOrder order_;                      ///< which frames AddFrame takes
  std::vector<int64_t> rejected_tracks_;  ///< sorted: tracks ended by the gate
  std::vector<double> gate_quantiles_;    ///< GateQuantile's cache, by dof (NaN: not yet)
  EstimatorStats stats_;
  std::vector<InsertedFeature> inserted_;
};

}  // namespace viomc::estimators::ekf
