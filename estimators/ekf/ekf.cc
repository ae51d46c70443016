#include "estimators/ekf/ekf.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "core/time.h"
#include "estimators/ekf/ekf_updater.h"
#include "estimators/ekf/feature_insertion.h"

namespace viomc::estimators::ekf {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

Ekf::Ekf(const SensorModel& sensors, const EkfOptions& options)
    : sensors_(sensors),
      options_(options),
      initializer_(options, sensors.camera, sensors.assumed_sigma_px) {}

void Ekf::Initialize(const core::NavState& x0, const core::NavCovariance& P0) {
  state_ = EkfState();
  inserted_.clear();
  state_.imu = x0;
  state_.imu_fej = {x0.R_sb, x0.T_sb, x0.V_sb};
  state_.g_bc = sensors_.g_bc;
  state_.P = Eigen::MatrixXd::Zero(kCoreDim, kCoreDim);
  state_.P.topLeftCorner<kImuDim, kImuDim>() = P0;
  state_.P.block<6, 6>(kExtrinsicsOffset, kExtrinsicsOffset) =
      Eigen::Matrix<double, 6, 6>::Identity() * std::pow(options_.extrinsics_prior_std, 2);
  Phi_pending_.setIdentity();
  has_sample_ = false;
  order_.Start(x0.t_ns);
}

void Ekf::PropagateTo(int64_t t_ns) {
  if (!has_sample_ || t_ns <= state_.imu.t_ns) return;
  const double dt = core::ToSeconds(t_ns - state_.imu.t_ns);
  core::ImuSample held = last_sample_;
  held.t_ns = state_.imu.t_ns;
  const ImuTransition tr =
      PropagateImu(&state_.imu, held, dt, sensors_.gravity_s, sensors_.imu,
                   options_.first_estimate_jacobians ? &state_.imu_fej : nullptr);
  state_.imu.t_ns = t_ns;
  state_.imu_fej = {state_.imu.R_sb, state_.imu.T_sb, state_.imu.V_sb};
  auto P_II = state_.P.topLeftCorner<kImuDim, kImuDim>();
  P_II = (tr.Phi * P_II * tr.Phi.transpose() + tr.Q).eval();
  Phi_pending_ = (tr.Phi * Phi_pending_).eval();
}

void Ekf::FlushCovariance() {
  const int n = state_.Dim();
  if (n > kImuDim && !Phi_pending_.isIdentity(0.0)) {
    auto P_IX = state_.P.block(0, kImuDim, kImuDim, n - kImuDim);
    P_IX = (Phi_pending_ * P_IX).eval();
    state_.P.block(kImuDim, 0, n - kImuDim, kImuDim) = P_IX.transpose();
  }
  Phi_pending_.setIdentity();
}

void Ekf::AddImu(const core::ImuSample& s) {
  const auto start = Clock::now();
  order_.Imu(s.t_ns);
  PropagateTo(s.t_ns);
  if (!has_sample_ && s.t_ns > state_.imu.t_ns) state_.imu.t_ns = s.t_ns;
  last_sample_ = s;
  has_sample_ = true;
  stats_.propagate_time_s += Seconds(start);
}

void Ekf::AddFrame(const core::FeatureFrame& f) {
  if (!order_.Take(f.t_ns)) return;
  const auto start = Clock::now();
  PropagateTo(f.t_ns);
  FlushCovariance();
  Update(f);
  const bool joint = options_.insertion == Insertion::kJoint;
  if (joint) UpdateCloneWindow();
  InsertFeatures(f);
  if (joint) {  // sightings matter only at poses in the state
    std::vector<int64_t> frames;
    for (const Group& g : state_.groups) frames.push_back(g.frame);
    std::sort(frames.begin(), frames.end());
    initializer_.KeepSightings(frames);
  }
  ++frame_count_;
  ++stats_.frames;
  stats_.features_in_state = static_cast<int>(state_.features.size());
  stats_.features_in_state_sum += stats_.features_in_state;
  stats_.update_time_s += Seconds(start);
}

void Ekf::Update(const core::FeatureFrame& f) {
  const UpdateOutcome outcome = UpdateWithFrame(f, sensors_, options_, &state_);
  stats_.gating_rejections += outcome.rejected;
  rejected_tracks_.insert(rejected_tracks_.end(), outcome.rejected_tracks.begin(),
                          outcome.rejected_tracks.end());
  std::sort(rejected_tracks_.begin(), rejected_tracks_.end());
}

void Ekf::InsertFeatures(const core::FeatureFrame& f) {
  const core::Pose g_sc = core::Pose{state_.imu.R_sb, state_.imu.T_sb} * state_.g_bc;
  std::vector<core::FeatureObservation> outside;
  outside.reserve(f.features.size());
  {
    std::vector<int64_t> in_state;
    for (const Feature& feature : state_.features) in_state.push_back(feature.track_id);
    std::sort(in_state.begin(), in_state.end());
    for (const auto& o : f.features) {
      if (std::binary_search(in_state.begin(), in_state.end(), o.track_id)) continue;
      if (std::binary_search(rejected_tracks_.begin(), rejected_tracks_.end(), o.track_id)) {
        continue;
      }
      outside.push_back(o);
    }
  }
  initializer_.AddFrame(frame_count_, g_sc, outside);

  const int free = options_.max_features - static_cast<int>(state_.features.size());
  if (free <= 0 || (free < options_.min_insert_batch && !state_.features.empty())) return;
  std::vector<int64_t> ready = initializer_.Ready();
  if (ready.empty()) return;
  if (options_.insertion == Insertion::kJoint) {
    InsertJoint(f, ready, free);
    return;
  }
  if (static_cast<int>(ready.size()) > free) ready.resize(free);
  InsertSubfilter(f, ready);
}

void Ekf::InsertSubfilter(const core::FeatureFrame& f, const std::vector<int64_t>& ready) {
  const core::Pose g_sc = core::Pose{state_.imu.R_sb, state_.imu.T_sb} * state_.g_bc;
  // A new group at this frame, or (when groups are at their limit) the newest group.
  if (static_cast<int>(state_.groups.size()) < options_.max_groups) {
    AddGroup(&state_, next_group_id_++, frame_count_);
  }
  const Group group = state_.groups.back();
  const core::Pose g_crs = (group.g_sb * state_.g_bc).Inverse();
  std::unordered_map<int64_t, core::Vec2> uv_of_track;
  for (const auto& o : f.features) uv_of_track.emplace(o.track_id, o.uv);
  const core::PinholeCamera& cam = sensors_.camera;
  const double sigma = sensors_.assumed_sigma_px;
  // A feature is measured in this frame's camera: its bearing from the pixel (pixel noise only),
  // its log depth from the subfilter (std scaled by insert_log_depth_std_scale). It is then
  // expressed in its group's camera, the identity map for a group cloned at this frame; for an
  // older group the relative pose between the two is taken as known.
  const core::Pose g_cr_c = g_crs * g_sc;
  std::vector<Feature> new_features;
  std::vector<core::Mat3> new_covariances;
  for (int64_t id : ready) {
    const Candidate& c = initializer_.Get(id);
    const core::Vec3 X_c = g_sc.Inverse() * (c.g_sc0 * PointOfLogDepth(c.p));
    if (!(X_c.z() > options_.min_depth)) {
      initializer_.Remove(id);
      continue;
    }
    const core::Vec2& uv = uv_of_track.at(id);
    const core::Vec3 p_c((uv.x() - cam.cx) / cam.fx, (uv.y() - cam.cy) / cam.fy, std::log(X_c.z()));
    core::Mat3 P_c = core::Mat3::Zero();
    P_c(0, 0) = std::pow(sigma / cam.fx, 2);
    P_c(1, 1) = std::pow(sigma / cam.fy, 2);
    double log_depth_var = c.P(2, 2);
    if (options_.subfilter_depth_transfer) {
      // d log z_c / d p_0 through X_c = g_cc0 X_c0(p_0): about z_0 / z_c on the log depth.
      Mat3 d_X0_d_p0, d_pc_d_Xc;
      PointOfLogDepth(c.p, &d_X0_d_p0);
      LogDepthParameters(X_c, &d_pc_d_Xc);
      const Eigen::RowVector3d J = d_pc_d_Xc.row(2) * (g_sc.Inverse() * c.g_sc0).R * d_X0_d_p0;
      log_depth_var = J * c.P * J.transpose();
    }
    P_c(2, 2) = log_depth_var * std::pow(options_.insert_log_depth_std_scale, 2);
    core::Mat3 d_X_d_p, d_pr_d_X;
    const core::Vec3 X_cr = g_cr_c * PointOfLogDepth(p_c, &d_X_d_p);
    if (!(X_cr.z() > options_.min_depth)) {
      initializer_.Remove(id);
      continue;
    }
    Feature feature;
    feature.track_id = id;
    feature.group_id = group.id;
    feature.p = LogDepthParameters(X_cr, &d_pr_d_X);
    const core::Mat3 J = d_pr_d_X * g_cr_c.R * d_X_d_p;
    new_features.push_back(feature);
    new_covariances.push_back(J * P_c * J.transpose());
    initializer_.Remove(id);
    ++stats_.features_initialized;
  }
  AddFeatures(&state_, new_features, new_covariances);
  for (size_t j = state_.features.size() - new_features.size(); j < state_.features.size(); ++j) {
    RecordInsertion(j);
  }
  // A group created for features that all failed to attach is removed again.
  RemoveFeatures(&state_, std::vector<char>(state_.features.size(), 0));
}

void Ekf::RecordInsertion(size_t j) {
  const Feature& feature = state_.features[j];
  const int w = feature.index + 2;
  inserted_.push_back(
      {feature.track_id, state_.FindGroup(feature.group_id)->t_ns, feature.p.z(), state_.P(w, w)});
}

double Ekf::GateQuantile(int dof) {
  if (options_.gate_probability >= 1.0) return INFINITY;
  if (static_cast<int>(gate_quantiles_.size()) <= dof) gate_quantiles_.resize(dof + 1, NAN);
  double& q = gate_quantiles_[dof];
  if (std::isnan(q)) {
    q = boost::math::quantile(boost::math::chi_squared(dof), options_.gate_probability);
  }
  return q;
}

void Ekf::UpdateCloneWindow() {
  // Clones of the frames (frame_count_ - window * stride, frame_count_] stay.
  const int64_t oldest = frame_count_ - int64_t{options_.clone_window} * options_.clone_stride;
  bool dropped = false;
  for (Group& g : state_.groups) {
    if (g.window && g.frame <= oldest) {
      g.window = false;
      dropped = true;
    }
  }
  if (dropped) RemoveFeatures(&state_, std::vector<char>(state_.features.size(), 0));
  if (options_.clone_window > 0 && frame_count_ % options_.clone_stride == 0) {
    AddGroup(&state_, next_group_id_++, frame_count_);
    state_.groups.back().window = true;
  }
}

void Ekf::InsertJoint(const core::FeatureFrame& f, const std::vector<int64_t>& ready, int free) {
  // The anchor: this frame's pose in the state (a clone, or a new group), or the newest group
  // holding features when max_groups of them do.
  auto has_features = [&](const Group& g) {
    for (const Feature& x : state_.features) {
      if (x.group_id == g.id) return true;
    }
    return false;
  };
  int anchored = 0;
  for (const Group& g : state_.groups) anchored += has_features(g);
  int64_t anchor_id = -1;
  if (anchored < options_.max_groups) {
    for (const Group& g : state_.groups) {
      if (g.frame == frame_count_) anchor_id = g.id;
    }
    if (anchor_id < 0) {
      AddGroup(&state_, next_group_id_++, frame_count_);
      anchor_id = state_.groups.back().id;
    }
  } else {
    for (const Group& g : state_.groups) {
      if (has_features(g)) anchor_id = g.id;
    }
  }
  std::unordered_map<int64_t, core::Vec2> uv_of_track;
  for (const auto& o : f.features) uv_of_track.emplace(o.track_id, o.uv);
  const double sigma2 = sensors_.assumed_sigma_px * sensors_.assumed_sigma_px;
  const double min_depth = options_.min_depth;
  int inserted = 0;
  for (int64_t id : ready) {
    if (inserted >= free) break;
    const Candidate& c = initializer_.Get(id);
    // Views: this frame at the current pose, then the sightings at clones and groups.
    std::vector<InsertionView> views;
    views.push_back({{state_.imu.R_sb, state_.imu.T_sb},
                     {state_.imu_fej.R_sb, state_.imu_fej.T_sb},
                     core::kRot,
                     uv_of_track.at(id)});
    for (const auto& [frame, uv] : c.sightings) {
      if (frame == frame_count_) continue;
      for (const Group& g : state_.groups) {
        if (g.frame == frame) views.push_back({g.g_sb, g.g_sb_fej, g.index, uv});
      }
    }
    if (views.size() < 2) continue;  // wait for sightings at poses in the state
    const Group& anchor = *state_.FindGroup(anchor_id);
    // Start from the subfilter's point, in the anchor's camera.
    const core::Vec3 X_cr =
        (anchor.g_sb * state_.g_bc).Inverse() * (c.g_sc0 * PointOfLogDepth(c.p));
    core::Vec3 p = LogDepthParameters(X_cr);
    Eigen::MatrixXd H_x;
    Eigen::Matrix<double, Eigen::Dynamic, 3> H_f;
    Eigen::VectorXd r;
    if (!(X_cr.z() > min_depth) ||
        !RefineFeature(views, anchor.g_sb, state_.g_bc, sensors_.camera, min_depth, &p) ||
        !(std::exp(p.z()) >= min_depth && std::exp(p.z()) <= options_.max_depth) ||
        !LinearizeViews(views, anchor, state_.g_bc, sensors_.camera, min_depth, p, state_.Dim(),
                        options_.first_estimate_jacobians, &H_x, &H_f, &r)) {
      initializer_.Remove(id);
      continue;
    }
    const double max_d2 = GateQuantile(static_cast<int>(r.size()) - 3);
    const LinearInitialization init = InitializeLinear(state_.P, H_x, H_f, r, sigma2, max_d2,
                                                       std::pow(options_.max_log_depth_std, 2));
    if (!(init.d2 <= max_d2)) {
      ++stats_.gating_rejections;
      initializer_.Remove(id);
      continue;
    }
    if (!init.accepted) continue;  // depth not yet certain enough: try again later
    Feature feature;
    feature.track_id = id;
    feature.group_id = anchor_id;
    feature.p = p;
    AddInitializedFeature(&state_, feature, init);
    RecordInsertion(state_.features.size() - 1);
    initializer_.Remove(id);
    ++stats_.features_initialized;
    ++inserted;
  }
  // A new group that no feature attached to is removed again (a window clone stays).
  RemoveFeatures(&state_, std::vector<char>(state_.features.size(), 0));
}

core::NavEstimate Ekf::Latest() const {
  core::NavEstimate e;
  e.x = state_.imu;
  e.P = state_.P.topLeftCorner<kImuDim, kImuDim>();
  return e;
}

}  // namespace viomc::estimators::ekf
