#include "estimators/ekf/ekf_state.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>

namespace viomc::estimators::ekf {

const Group* EkfState::FindGroup(int64_t id) const {
  for (const Group& g : groups) {
    if (g.id == id) return &g;
  }
  return nullptr;
}

void Reindex(EkfState* state) {
  int index = kCoreDim;
  for (Group& g : state->groups) {
    g.index = index;
    index += kGroupDim;
  }
  for (Feature& f : state->features) {
    f.index = index;
    index += kFeatureDim;
  }
}

namespace {

/// Inserts `count` zero rows and columns at `at`.
void InsertZeros(Eigen::MatrixXd* P, int at, int count) {
  const int n = static_cast<int>(P->rows());
  Eigen::MatrixXd Q(n + count, n + count);
  const int tail = n - at;
  Q.middleRows(at, count).setZero();
  Q.middleCols(at, count).setZero();
  Q.topLeftCorner(at, at) = P->topLeftCorner(at, at);
  Q.topRightCorner(at, tail) = P->topRightCorner(at, tail);
  Q.bottomLeftCorner(tail, at) = P->bottomLeftCorner(tail, at);
  Q.bottomRightCorner(tail, tail) = P->bottomRightCorner(tail, tail);
  P->swap(Q);
}

}  // namespace

void AddGroup(EkfState* state, int64_t id, int64_t frame) {
  // Groups sit before the features: insert the clone's rows at the end of the groups.
  const int at = kCoreDim + kGroupDim * static_cast<int>(state->groups.size());
  Eigen::MatrixXd& P = state->P;
  InsertZeros(&P, at, kGroupDim);
  // The clone's error is (dtheta, dT) of the current pose: copy those rows and columns.
  const int n = static_cast<int>(P.rows());
  P.block(at, 0, kGroupDim, n) = P.block(core::kRot, 0, kGroupDim, n);
  P.block(0, at, n, kGroupDim) = P.block(0, core::kRot, n, kGroupDim);
  P.block(at, at, kGroupDim, kGroupDim) = P.block(core::kRot, core::kRot, kGroupDim, kGroupDim);
  Group g;
  g.id = id;
  g.g_sb = {state->imu.R_sb, state->imu.T_sb};
  g.g_sb_fej = {state->imu_fej.R_sb, state->imu_fej.T_sb};
  g.frame = frame;
  g.t_ns = state->imu.t_ns;
  state->groups.push_back(g);
  Reindex(state);
}

void AddFeature(EkfState* state, const Feature& feature, const Mat3& P_ff) {
  AddFeatures(state, {feature}, {P_ff});
}

void AddFeatures(EkfState* state, const std::vector<Feature>& features,
                 const std::vector<Mat3>& P_ff) {
  if (features.empty()) return;
  const int at = static_cast<int>(state->P.rows());
  InsertZeros(&state->P, at, kFeatureDim * static_cast<int>(features.size()));
  for (size_t j = 0; j < features.size(); ++j) {
    state->P.block<3, 3>(at + kFeatureDim * static_cast<int>(j),
                         at + kFeatureDim * static_cast<int>(j)) = P_ff[j];
    state->features.push_back(features[j]);
  }
  Reindex(state);
}

void RemoveFeatures(EkfState* state, const std::vector<char>& remove) {
  std::vector<int> keep_columns;
  keep_columns.reserve(state->P.rows());
  for (int i = 0; i < kCoreDim; ++i) keep_columns.push_back(i);
  std::vector<Feature> features;
  for (size_t j = 0; j < state->features.size(); ++j) {
    if (!remove[j]) features.push_back(state->features[j]);
  }
  std::vector<Group> groups;
  for (const Group& g : state->groups) {
    bool used = false;
    for (const Feature& f : features) used = used || f.group_id == g.id;
    if (used || g.window) {
      groups.push_back(g);
      for (int i = 0; i < kGroupDim; ++i) keep_columns.push_back(g.index + i);
    }
  }
  for (const Feature& f : features) {
    for (int i = 0; i < kFeatureDim; ++i) keep_columns.push_back(f.index + i);
  }
  const int m = static_cast<int>(keep_columns.size());
  if (m != state->P.rows()) {
    // The kept indices as runs of consecutive ones: (first old index, first new index, length).
    struct Run {
      int from, to, length;
    };
    std::vector<Run> runs;
    for (int i = 0; i < m; ++i) {
      if (!runs.empty() && runs.back().from + runs.back().length == keep_columns[i]) {
        ++runs.back().length;
      } else {
        runs.push_back({keep_columns[i], i, 1});
      }
    }
    Eigen::MatrixXd Q(m, m);
    for (const Run& c : runs) {
      for (const Run& r : runs) {
        Q.block(r.to, c.to, r.length, c.length) =
            state->P.block(r.from, c.from, r.length, c.length);
      }
    }
    state->P.swap(Q);
  }
  state->groups.swap(groups);
  state->features.swap(features);
  Reindex(state);
}

LinearInitialization InitializeLinear(const Eigen::MatrixXd& P, const Eigen::MatrixXd& H_x,
                                      const Eigen::Matrix<double, Eigen::Dynamic, 3>& H_f,
                                      const Eigen::VectorXd& r, double sigma2, double max_d2,
                                      double max_log_depth_var) {
  const int n = static_cast<int>(P.rows());
  const int rows = static_cast<int>(H_f.rows());
  // The columns H_x touches, and Q^T [H_x r] on them.
  std::vector<int> columns;
  for (int j = 0; j < n; ++j) {
    if (!H_x.col(j).isZero(0.0)) columns.push_back(j);
  }
  const int c = static_cast<int>(columns.size());
  Eigen::MatrixXd Qt_Hx_r(rows, c + 1);
  for (int k = 0; k < c; ++k) Qt_Hx_r.col(k) = H_x.col(columns[k]);
  Qt_Hx_r.col(c) = r;
  const Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 3>> qr(H_f);
  Qt_Hx_r.applyOnTheLeft(qr.householderQ().transpose());
  const Mat3 H_f1 = qr.matrixQR().topRows<3>().triangularView<Eigen::Upper>();
  const Mat3 H_f1_inv = H_f1.inverse();
  const Eigen::MatrixXd H_x1 = Qt_Hx_r.topLeftCorner(3, c);
  const Eigen::MatrixXd H_x2 = Qt_Hx_r.bottomLeftCorner(rows - 3, c);
  const Vec3 r1 = Qt_Hx_r.topRightCorner<3, 1>();
  const Eigen::VectorXd r2 = Qt_Hx_r.bottomRightCorner(rows - 3, 1);
  Eigen::MatrixXd P_cc(c, c);
  for (int a = 0; a < c; ++a) {
    for (int b = 0; b < c; ++b) P_cc(a, b) = P(columns[a], columns[b]);
  }

  LinearInitialization out;
  out.dof = rows - 3;
  // The augmented prior, df = H_f1^-1 (r1 - H_x1 dx - n1), on the compact columns:
  //   P_fc = -H_f1^-1 H_x1 P_cc,  P_ff = H_f1^-1 (H_x1 P_cc H_x1^T + s^2 I) H_f1^-T.
  const Eigen::MatrixXd P_fc = -H_f1_inv * H_x1 * P_cc;  // 3 x c
  const Mat3 P_ff = H_f1_inv * (H_x1 * P_cc * H_x1.transpose() + Mat3::Identity() * sigma2) *
                    H_f1_inv.transpose();
  // The update with the bottom rows: S = H_x2 P_cc H_x2^T + s^2 I = L L^T.
  const Eigen::MatrixXd P_c_Ht = P_cc * H_x2.transpose();  // c x (rows - 3)
  Eigen::MatrixXd S = H_x2 * P_c_Ht;
  S = 0.5 * (S + S.transpose()).eval();
  S.diagonal().array() += sigma2;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::VectorXd w = llt.matrixL().solve(r2);
  out.d2 = w.squaredNorm();
  Eigen::Matrix<double, 3, Eigen::Dynamic> Y_f = P_fc * H_x2.transpose();  // P_f H^T
  llt.matrixU().solveInPlace<Eigen::OnTheRight>(Y_f);
  out.log_depth_var = P_ff(2, 2) - Y_f.row(2).squaredNorm();
  out.accepted = out.d2 <= max_d2 && out.log_depth_var <= max_log_depth_var;
  if (!out.accepted) return out;

  // The whole augmented covariance: P_xf = -P[:, c] H_x1^T H_f1^-T.
  Eigen::MatrixXd P_xc(n, c);
  for (int k = 0; k < c; ++k) P_xc.col(k) = P.col(columns[k]);
  Eigen::MatrixXd Pa(n + 3, n + 3);
  Pa.topLeftCorner(n, n) = P;
  Pa.topRightCorner(n, 3) = -P_xc * H_x1.transpose() * H_f1_inv.transpose();
  Pa.bottomLeftCorner(3, n) = Pa.topRightCorner(n, 3).transpose();
  Pa.bottomRightCorner<3, 3>() = P_ff;
  // Y = Pa H^T L^-T with H = [H_x2 on the columns, 0 on the feature]; dx = Y L^-1 r2 on top of
  // the feature's df = H_f1^-1 r1; Pa <- Pa - Y Y^T.
  Eigen::MatrixXd Y(n + 3, rows - 3);
  Y.topRows(n) = P_xc * H_x2.transpose();
  Y.bottomRows<3>() = P_fc * H_x2.transpose();
  llt.matrixU().solveInPlace<Eigen::OnTheRight>(Y);
  out.dx = Y * w;
  out.dx.tail<3>() += H_f1_inv * r1;
  Pa.selfadjointView<Eigen::Lower>().rankUpdate(Y, -1.0);
  Pa.triangularView<Eigen::StrictlyUpper>() = Pa.transpose();
  out.P = std::move(Pa);
  return out;
}

void AddInitializedFeature(EkfState* state, const Feature& feature,
                           const LinearInitialization& init) {
  state->features.push_back(feature);
  Reindex(state);
  state->P = init.P;
  ApplyCorrection(state, init.dx);
}

void ApplyCorrection(EkfState* state, const Eigen::VectorXd& dx) {
  core::NavState& x = state->imu;
  x.R_sb = x.R_sb * core::Exp(dx.segment<3>(core::kRot));
  x.T_sb += dx.segment<3>(core::kPos);
  x.V_sb += dx.segment<3>(core::kVel);
  x.b_g += dx.segment<3>(core::kBg);
  x.b_a += dx.segment<3>(core::kBa);
  state->g_bc.R = state->g_bc.R * core::Exp(dx.segment<3>(kExtrinsicsOffset));
  state->g_bc.T += dx.segment<3>(kExtrinsicsOffset + 3);
  for (Group& g : state->groups) {
    g.g_sb.R = g.g_sb.R * core::Exp(dx.segment<3>(g.index));
    g.g_sb.T += dx.segment<3>(g.index + 3);
  }
  for (Feature& f : state->features) f.p += dx.segment<3>(f.index);
}

void Symmetrize(Eigen::MatrixXd* P) { *P = 0.5 * (*P + P->transpose()).eval(); }

Vec3 FeatureInWorld(const Feature& feature, const core::Pose& g_sbr, const core::Pose& g_bc) {
  const double z = std::exp(feature.p.z());
  const Vec3 X_cr(feature.p.x() * z, feature.p.y() * z, z);
  return g_sbr * (g_bc * X_cr);
}

}  // namespace viomc::estimators::ekf
