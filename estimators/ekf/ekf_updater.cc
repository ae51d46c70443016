#include "estimators/ekf/ekf_updater.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <unordered_map>

#include "estimators/ekf/ekf_measurement.h"
#include "estimators/track_gate.h"

namespace viomc::estimators::ekf {

UpdateOutcome UpdateWithFrame(const core::FeatureFrame& f, const SensorModel& sensors,
                              const EkfOptions& options, EkfState* state) {
  UpdateOutcome outcome;
  EkfState& state_ = *state;
  const SensorModel& sensors_ = sensors;
  const EkfOptions& options_ = options;
  std::unordered_map<int64_t, core::Vec2> uv_of_track;
  uv_of_track.reserve(f.features.size());
  for (const auto& o : f.features) uv_of_track.emplace(o.track_id, o.uv);

  const int n = state_.Dim();
  const core::Pose g_sb{state_.imu.R_sb, state_.imu.T_sb};
  const core::Pose g_sb_fej{state_.imu_fej.R_sb, state_.imu_fej.T_sb};
  const double sigma2 = sensors_.assumed_sigma_px * sensors_.assumed_sigma_px;
  const double gate =
      options_.gate_probability < 1.0 ? -2.0 * std::log1p(-options_.gate_probability) : INFINITY;
  std::vector<char> remove(state_.features.size(), 0);
  // Per accepted feature: the 21 state columns its measurement touches, and H on them.
  struct Row {
    int columns[21];
    Eigen::Matrix<double, 2, 21> H;
    core::Vec2 r;
  };
  std::vector<Row> rows;
  rows.reserve(state_.features.size());
  for (size_t j = 0; j < state_.features.size(); ++j) {
    const Feature& feature = state_.features[j];
    const auto it = uv_of_track.find(feature.track_id);
    if (it == uv_of_track.end()) {
      remove[j] = 1;  // the track ended
      ++outcome.ended;
      continue;
    }
    const Group* group = state_.FindGroup(feature.group_id);
    core::Vec2 predicted;
    FeatureJacobians J;
    // Residual at the estimate; Jacobians there or (FEJ) at the poses' first estimates.
    const bool fej = options_.first_estimate_jacobians;
    core::Vec2 predicted_fej;
    if (!PredictFeature(feature.p, group->g_sb, g_sb, state_.g_bc, sensors_.camera, &predicted,
                        fej ? nullptr : &J) ||
        (fej && !PredictFeature(feature.p, group->g_sb_fej, g_sb_fej, state_.g_bc, sensors_.camera,
                                &predicted_fej, &J))) {
      remove[j] = 1;
      continue;
    }
    Row row;
    for (int i = 0; i < 6; ++i) {
      row.columns[i] = core::kRot + i;
      row.columns[6 + i] = kExtrinsicsOffset + i;
      row.columns[12 + i] = group->index + i;
    }
    for (int i = 0; i < 3; ++i) row.columns[18 + i] = feature.index + i;
    row.H << J.d_uv_d_pose, J.d_uv_d_extrinsics, J.d_uv_d_group, J.d_uv_d_feature;
    row.r = it->second - predicted;
    // Gate: d^2 = r^T (H P H^T + sigma^2 I)^-1 r against the 2-dof chi-square quantile.
    Eigen::Matrix<double, 21, 21> P_local;
    for (int c = 0; c < 21; ++c) {
      for (int r = 0; r < 21; ++r) P_local(r, c) = state_.P(row.columns[r], row.columns[c]);
    }
    const Eigen::Matrix2d S =
        row.H * P_local * row.H.transpose() + Eigen::Matrix2d::Identity() * sigma2;
    const bool rejected = row.r.dot(S.ldlt().solve(row.r)) > gate;
    if (GateEndsTrack(rejected, options_.gate_frames_to_end_track,
                      &state_.features[j].rejected_frames)) {
      remove[j] = 1;
      outcome.rejected_tracks.push_back(feature.track_id);
    }
    if (rejected) {
      ++outcome.rejected;
      continue;
    }
    rows.push_back(row);
  }

  if (!rows.empty()) {
    const int m = 2 * static_cast<int>(rows.size());
    // Every row block touches the same 12 columns (current pose [0, 6), extrinsics [15, 21)),
    // then 6 of its group and 3 of its feature. P H^T and S = H P H^T are formed block by block:
    //   P H^T = P[:, pose] H_pose^T + P[:, ext] H_ext^T
    //           + sum_k (P[:, g_k] H_g,k^T + P[:, f_k] H_f,k^T)
    // (the shared part is one n x 12 x m product), never with a dense H.
    Eigen::MatrixXd H_shared(m, 12);
    for (size_t k = 0; k < rows.size(); ++k)
      H_shared.middleRows<2>(2 * k) = rows[k].H.leftCols<12>();
    const auto& P = state_.P;
    Eigen::MatrixXd PHt(n, m);
    PHt.noalias() = P.leftCols<6>() * H_shared.leftCols<6>().transpose();
    PHt.noalias() += P.middleCols<6>(kExtrinsicsOffset) * H_shared.rightCols<6>().transpose();
    for (size_t k = 0; k < rows.size(); ++k) {
      const Row& row = rows[k];
      auto block = PHt.middleCols<2>(2 * k);
      block.noalias() += P.middleCols<6>(row.columns[12]) * row.H.block<2, 6>(0, 12).transpose();
      block.noalias() += P.middleCols<3>(row.columns[18]) * row.H.rightCols<3>().transpose();
    }
    // S = H (P H^T) + s^2 I, with H applied to the rows of P H^T the same way.
    Eigen::MatrixXd S(m, m);
    S.noalias() = H_shared.leftCols<6>() * PHt.topRows<6>();
    S.noalias() += H_shared.rightCols<6>() * PHt.middleRows<6>(kExtrinsicsOffset);
    for (size_t k = 0; k < rows.size(); ++k) {
      const Row& row = rows[k];
      auto block = S.middleRows<2>(2 * k);
      block.noalias() += row.H.block<2, 6>(0, 12) * PHt.middleRows<6>(row.columns[12]);
      block.noalias() += row.H.rightCols<3>() * PHt.middleRows<3>(row.columns[18]);
    }
    S = 0.5 * (S + S.transpose()).eval();
    S.diagonal().array() += sigma2;
    Eigen::VectorXd r(m);
    for (size_t k = 0; k < rows.size(); ++k) r.segment<2>(2 * k) = rows[k].r;
    // With S = L L^T and Y = P H^T L^-T (n x m): dx = Y L^-1 r and P <- P - Y Y^T, a symmetric
    // rank-m downdate equal to the Joseph form at the optimal gain (only its lower half is
    // computed, then mirrored).
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    llt.matrixU().solveInPlace<Eigen::OnTheRight>(PHt);
    llt.matrixL().solveInPlace(r);
    const Eigen::VectorXd dx = PHt * r;
    state_.P.selfadjointView<Eigen::Lower>().rankUpdate(PHt, -1.0);
    state_.P.triangularView<Eigen::StrictlyUpper>() = state_.P.transpose();
    ApplyCorrection(&state_, dx);
  }
  outcome.updated = static_cast<int>(rows.size());
  RemoveFeatures(&state_, remove);
  return outcome;
}

}  // namespace viomc::estimators::ekf
