#include "estimators/ekf/feature_initializer.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace viomc::estimators::ekf {

using core::Mat3;
using core::Vec2;
using core::Vec3;

namespace {

/// Views kept per candidate while it waits for parallax: the first and the newest ones.
constexpr size_t kMaxPending = 64;

}  // namespace

Vec3 LogDepthParameters(const Vec3& X_c, Mat3* d_p_d_X_c) {
  const double iz = 1.0 / X_c.z();
  if (d_p_d_X_c) {
    *d_p_d_X_c << iz, 0.0, -X_c.x() * iz * iz, 0.0, iz, -X_c.y() * iz * iz, 0.0, 0.0, iz;
  }
  return {X_c.x() * iz, X_c.y() * iz, std::log(X_c.z())};
}

Vec3 PointOfLogDepth(const Vec3& p, Mat3* d_X_c_d_p) {
  const double z = std::exp(p.z());
  if (d_X_c_d_p) *d_X_c_d_p << z, 0.0, p.x() * z, 0.0, z, p.y() * z, 0.0, 0.0, z;
  return {p.x() * z, p.y() * z, z};
}

FeatureInitializer::FeatureInitializer(const EkfOptions& options, const core::PinholeCamera& camera,
                                       double sigma_px)
    : options_(options), camera_(camera), sigma_px_(sigma_px) {
  triangulation_ = EstimatorTriangulationOptions(options.min_parallax_deg, options.min_depth,
                                                 options.max_depth, sigma_px, camera.fx);
}

void FeatureInitializer::AddFrame(int64_t frame, const core::Pose& g_sc,
                                  const std::vector<core::FeatureObservation>& observations) {
  for (const core::FeatureObservation& o : observations) {
    const auto [it, created] = candidates_.try_emplace(o.track_id);
    Candidate& c = it->second;
    c.track_id = o.track_id;
    if (created) c.first_frame = frame;
    c.last_frame = frame;
    if (options_.insertion == Insertion::kJoint) c.sightings.emplace_back(frame, o.uv);
    if (c.initialized) {
      Update(&c, g_sc, o.uv);
      continue;
    }
    if (c.pending.size() >= kMaxPending) c.pending.erase(c.pending.begin() + 1);
    c.pending.push_back({g_sc, o.uv});
    if (c.pending.size() >= 2) Triangulate(&c);
  }
  for (auto it = candidates_.begin(); it != candidates_.end();) {
    it = it->second.last_frame == frame ? std::next(it) : candidates_.erase(it);
  }
}

void FeatureInitializer::Triangulate(Candidate* c) const {
  const Observation& first = c->pending.front();
  const Observation& last = c->pending.back();
  const Vec3 f_0 = camera_.Unproject(first.uv).normalized();
  const Vec3 f_1 = camera_.Unproject(last.uv).normalized();
  const TwoViewTriangulation t =
      TriangulateTwoView(f_0, f_1, first.g_sc.Inverse() * last.g_sc, triangulation_);
  if (!t.ok) return;
  c->initialized = true;
  c->g_sc0 = first.g_sc;
  c->p = Vec3((first.uv.x() - camera_.cx) / camera_.fx, (first.uv.y() - camera_.cy) / camera_.fy,
              std::log(t.depth_0));
  c->P = Mat3::Zero();
  c->P(0, 0) = std::pow(sigma_px_ / camera_.fx, 2);
  c->P(1, 1) = std::pow(sigma_px_ / camera_.fy, 2);
  c->P(2, 2) = std::pow(options_.init_log_depth_std, 2);
  const std::vector<Observation> views(c->pending.begin() + 1, c->pending.end());
  c->pending.clear();
  for (const Observation& v : views) Update(c, v.g_sc, v.uv);
}

void FeatureInitializer::Update(Candidate* c, const core::Pose& g_sc, const Vec2& uv) const {
  Mat3 d_X0_d_p;
  const Vec3 X_c0 = PointOfLogDepth(c->p, &d_X0_d_p);
  const core::Pose g_cc0 = g_sc.Inverse() * c->g_sc0;
  const Vec3 X_c = g_cc0 * X_c0;
  if (!(X_c.z() > options_.min_depth)) return;
  Eigen::Matrix<double, 2, 3> d_uv_d_X;
  const Vec2 predicted = camera_.Project(X_c, &d_uv_d_X);
  const Eigen::Matrix<double, 2, 3> H = d_uv_d_X * g_cc0.R * d_X0_d_p;
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sigma_px_ * sigma_px_;
  const Eigen::Matrix2d S = H * c->P * H.transpose() + R;
  const Vec2 r = uv - predicted;
  // The same 2-dof gate as the filter's.
  const double gate =
      options_.gate_probability < 1.0 ? -2.0 * std::log1p(-options_.gate_probability) : INFINITY;
  if (r.dot(S.ldlt().solve(r)) > gate) {
    ++c->rejections;
    return;
  }
  const Eigen::Matrix<double, 3, 2> K = c->P * H.transpose() * S.inverse();
  c->p += K * r;
  const Mat3 I_KH = Mat3::Identity() - K * H;
  c->P = I_KH * c->P * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  ++c->updates;
}

void FeatureInitializer::KeepSightings(const std::vector<int64_t>& frames) {
  for (auto& [id, c] : candidates_) {
    auto& s = c.sightings;
    s.erase(std::remove_if(s.begin(), s.end(),
                           [&](const auto& v) {
                             return !std::binary_search(frames.begin(), frames.end(), v.first);
                           }),
            s.end());
  }
}

std::vector<int64_t> FeatureInitializer::Ready() const {
  const bool oldest = options_.candidate_order == CandidateOrder::kOldest;
  std::vector<std::pair<double, int64_t>> ready;
  for (const auto& [id, c] : candidates_) {
    if (!c.initialized || c.updates < options_.min_subfilter_updates) continue;
    const double depth = std::exp(c.p.z());
    if (depth < options_.min_depth || depth > options_.max_depth) continue;
    const double std_log_depth = std::sqrt(c.P(2, 2));
    if (!(std_log_depth <= options_.max_log_depth_std)) continue;
    ready.emplace_back(oldest ? static_cast<double>(c.first_frame) : std_log_depth, id);
  }
  std::sort(ready.begin(), ready.end());
  std::vector<int64_t> ids;
  ids.reserve(ready.size());
  for (const auto& r : ready) ids.push_back(r.second);
  return ids;
}

}  // namespace viomc::estimators::ekf
