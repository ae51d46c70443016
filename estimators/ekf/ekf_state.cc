#include "estimators/ekf/ekf_state.h"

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

void AddGroup(EkfState* state, int64_t id) {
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
    if (used) {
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
