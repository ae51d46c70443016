#include "estimators/swf/swf.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/time.h"
#include "core/validation.h"
#include "estimators/swf/imu_factor.h"
#include "estimators/swf/imu_preintegration.h"
#include "estimators/swf/marginalization.h"
#include "estimators/swf/pose_manifold.h"
#include "estimators/swf/reprojection_factor.h"
#include "estimators/triangulation.h"

namespace viomc::estimators::swf {

bool SwfOptions::IsValid(std::string* why) const {
  using core::CheckRange;
  if (loss != "huber" && loss != "cauchy" && loss != "none") {
    if (why) *why = "loss must be huber, cauchy or none (got '" + loss + "')";
    return false;
  }
  if (linear_solver != "dense-schur" && linear_solver != "sparse-schur") {
    if (why)
      *why = "linear-solver must be dense-schur or sparse-schur (got '" + linear_solver + "')";
    return false;
  }
  return CheckRange("window-size", window_size, 2, 100, why) &&
         CheckRange("min-keyframe-parallax-px", min_keyframe_parallax_px, 0, 1000, why) &&
         CheckRange("max-keyframe-interval", max_keyframe_interval_s, 1e-6, 100, why) &&
         CheckRange("min-keyframe-tracks", min_keyframe_tracks, 0, 100000, why) &&
         CheckRange("max-landmarks", max_landmarks, 1, 100000, why) &&
         CheckRange("min-track-views", min_track_views, 2, 100, why) &&
         CheckRange("min-parallax-deg", min_parallax_deg, 1e-6, 89.9, why) &&
         core::CheckPositive("min-depth", min_depth, why) &&
         CheckRange("max-depth", max_depth, min_depth * (1 + 1e-9), 1e9, why) &&
         CheckRange("loss-scale", loss_scale, 1e-9, 1e6, why) &&
         CheckRange("gate-probability", gate_probability, 1e-9, 1.0, why) &&
         CheckRange("max-iterations", max_iterations, 1, 1000, why) &&
         CheckRange("function-tolerance", function_tolerance, 1e-16, 1.0, why) &&
         core::CheckPositive("reintegrate-gyro-bias", reintegrate_gyro_bias, why) &&
         core::CheckPositive("reintegrate-accel-bias", reintegrate_accel_bias, why);
}

namespace {

using Clock = std::chrono::steady_clock;
using core::Vec2;
using core::Vec3;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

/// One window state.
struct State {
  int64_t id = 0;
  int64_t t_ns = 0;
  double pose[kPoseAmbient] = {0, 0, 0, 1, 0, 0, 0};
  double motion[kMotionSize] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  bool has_frame = false;
  bool keyframe = true;
  std::unique_ptr<ImuFactor> imu;  ///< from the previous state to this one
  ceres::ResidualBlockId imu_block = nullptr;
  std::unordered_map<int64_t, Vec2> sightings;  ///< every track of its frame

  core::NavState Nav() const {
    const core::Pose g = GetPose(pose);
    core::NavState x;
    x.t_ns = t_ns;
    x.R_sb = g.R;
    x.T_sb = g.T;
    x.V_sb = Eigen::Map<const Vec3>(motion);
    x.b_g = Eigen::Map<const Vec3>(motion + 3);
    x.b_a = Eigen::Map<const Vec3>(motion + 6);
    return x;
  }
  void Set(const core::NavState& x) {
    SetPose(x.R_sb, x.T_sb, pose);
    Eigen::Map<Vec3> motion_out(motion);
    motion_out = x.V_sb;
    Eigen::Map<Vec3>(motion + 3) = x.b_g;
    Eigen::Map<Vec3>(motion + 6) = x.b_a;
  }
};

/// A pixel residual of a landmark.
struct Sighting {
  int64_t state_id = 0;
  std::unique_ptr<ceres::CostFunction> cost;
  ceres::ResidualBlockId block = nullptr;
};

/// An inverse-depth landmark anchored in the camera of state anchor_id.
struct Landmark {
  int64_t track_id = 0;
  int64_t anchor_id = 0;
  double* inverse_depth = nullptr;  ///< (alpha, beta, rho): its slot of Impl::landmark_values_
  int slot = -1;
  std::vector<Sighting> sightings;
};

/// A sighting of a track that has no landmark yet.
struct PendingSighting {
  int64_t state_id = 0;
  Vec2 uv = Vec2::Zero();
};

}  // namespace

class Swf::Impl {
 public:
  Impl(const SensorModel& sensors, const SwfOptions& options)
      : sensors_(sensors), options_(options) {
    if (options_.loss == "huber") {
      loss_ = std::make_unique<ceres::HuberLoss>(options_.loss_scale);
    } else if (options_.loss == "cauchy") {
      loss_ = std::make_unique<ceres::CauchyLoss>(options_.loss_scale);
    }
    triangulation_.min_parallax_rad = options_.min_parallax_deg * M_PI / 180.0;
    triangulation_.min_depth = options_.min_depth;
    triangulation_.max_depth = options_.max_depth;
    triangulation_.max_angular_error_rad =
        std::clamp(5.0 * sensors_.assumed_sigma_px / sensors_.camera.fx, 1e-4, M_PI / 2);
    gate_ =
        options_.gate_probability < 1.0 ? -2.0 * std::log1p(-options_.gate_probability) : INFINITY;
    landmark_values_.assign(3 * static_cast<size_t>(options_.max_landmarks), 0.0);
  }

  void Initialize(const core::NavState& x0, const core::NavCovariance& P0);
  void AddImu(const core::ImuSample& s);
  void AddFrame(const core::FeatureFrame& f);

  core::NavEstimate latest_;
  EstimatorStats stats_;
  std::deque<std::unique_ptr<State>> states_;
  std::map<int64_t, std::unique_ptr<Landmark>> landmarks_;

 private:
  State* FindState(int64_t id) {
    for (auto& s : states_) {
      if (s->id == id) return s.get();
    }
    return nullptr;
  }
  bool InPrior(const State& s) const;
  std::vector<ImuStep> DropNewest();
  void RemoveOldest();
  void AddState(int64_t t_ns, std::vector<ImuStep> steps);
  void AddSightings(const core::FeatureFrame& f);
  void TriangulateNew();
  bool AddSighting(Landmark* l, int64_t state_id, const Vec2& uv);
  void RemoveLandmark(int64_t track_id);
  void RemoveResidual(ceres::ResidualBlockId block) {
    if (block) problem_->RemoveResidualBlock(block);
  }
  void SetPrior(std::unique_ptr<PriorFactor> prior);
  int Solve();
  void KeepSolveStart();
  void RestoreSolveStart();
  void Gate();
  void Relinearize();
  void UpdateLatest();
  void DecideKeyframe();
  std::vector<FactorRef> AllFactors();
  double SquaredResidual(const Sighting& s, const Landmark& l, bool* ok);

  SensorModel sensors_;
  SwfOptions options_;
  TriangulationOptions triangulation_;
  double gate_ = INFINITY;
  PoseManifold manifold_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Problem> problem_;
  std::unique_ptr<PriorFactor> prior_;
  ceres::ResidualBlockId prior_block_ = nullptr;
  std::map<int64_t, std::vector<PendingSighting>> pending_;
  std::set<int64_t> ended_;           ///< tracks ended by the gate
  std::vector<core::ImuSample> imu_;  ///< samples from the newest state (or dropped one) on
  int64_t integrated_until_ns_ = 0;   ///< time of the newest state created
  int64_t next_state_id_ = 0;
  /// The landmarks' parameter blocks: slot k is landmark_values_[3k, 3k + 3), max_landmarks
  /// slots in one array allocated once. Their address order is thus their slot order, which
  /// depends only on the trial (free slots are reused last-freed first), so the solver's
  /// ordering (Solve) is the same on any thread and heap.
  std::vector<double> landmark_values_;
  std::vector<int> free_slots_;  ///< back() is the next slot to use
  /// The values the last solve started from (for Swf::SolveLastWindowAgain).
  std::vector<std::pair<int64_t, std::array<double, kPoseAmbient + kMotionSize>>> start_states_;
  std::vector<std::pair<int64_t, std::array<double, 3>>> start_landmarks_;  ///< by track id

  friend class Swf;
};

void Swf::Impl::Initialize(const core::NavState& x0, const core::NavCovariance& P0) {
  landmarks_.clear();
  free_slots_.clear();
  for (int k = options_.max_landmarks - 1; k >= 0; --k) free_slots_.push_back(k);
  states_.clear();
  prior_.reset();
  prior_block_ = nullptr;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;
  problem_ = std::make_unique<ceres::Problem>(po);
  pending_.clear();
  ended_.clear();
  imu_.clear();
  next_state_id_ = 0;

  auto s = std::make_unique<State>();
  s->id = next_state_id_++;
  s->t_ns = x0.t_ns;
  s->Set(x0);
  problem_->AddParameterBlock(s->pose, kPoseAmbient, &manifold_);
  problem_->AddParameterBlock(s->motion, kMotionSize);
  integrated_until_ns_ = x0.t_ns;
  // The start prior: information P0^-1 about x0, as normal equations with b = 0.
  NormalEquations eq;
  eq.variables = {{s->pose, kPoseAmbient, true}, {s->motion, kMotionSize, false}};
  eq.offsets = {0, 6};
  eq.H = ScaledPseudoInverse(0.5 * (P0 + P0.transpose()));
  eq.b = Eigen::VectorXd::Zero(core::kNavDim);
  states_.push_back(std::move(s));
  SetPrior(PriorFactor::FromNormalEquations(eq));
  latest_.x = x0;
  latest_.P = P0;
}

void Swf::Impl::SetPrior(std::unique_ptr<PriorFactor> prior) {
  RemoveResidual(prior_block_);
  prior_block_ = nullptr;
  prior_ = std::move(prior);
  if (prior_ && prior_->num_residuals() > 0) {
    prior_block_ = problem_->AddResidualBlock(prior_.get(), nullptr, prior_->Blocks());
  }
}

bool Swf::Impl::InPrior(const State& s) const {
  if (!prior_block_) return false;
  for (const Variable& v : prior_->variables()) {
    if (v.values == s.pose || v.values == s.motion) return true;
  }
  return false;
}

void Swf::Impl::AddImu(const core::ImuSample& s) { imu_.push_back(s); }

std::vector<ImuStep> Swf::Impl::DropNewest() {
  State& n = *states_.back();
  for (const auto& [track, uv] : n.sightings) {
    const auto it = landmarks_.find(track);
    if (it != landmarks_.end()) {
      Landmark& l = *it->second;
      if (l.anchor_id == n.id) {
        RemoveLandmark(track);
        continue;
      }
      for (size_t k = 0; k < l.sightings.size(); ++k) {
        if (l.sightings[k].state_id != n.id) continue;
        RemoveResidual(l.sightings[k].block);
        l.sightings.erase(l.sightings.begin() + k);
        break;
      }
      if (l.sightings.size() < 2) RemoveLandmark(track);
    }
    const auto p = pending_.find(track);
    if (p != pending_.end() && !p->second.empty() && p->second.back().state_id == n.id) {
      p->second.pop_back();
      if (p->second.empty()) pending_.erase(p);
    }
  }
  std::vector<ImuStep> steps;
  if (n.imu) steps = n.imu->preintegration().steps();
  RemoveResidual(n.imu_block);
  problem_->RemoveParameterBlock(n.pose);
  problem_->RemoveParameterBlock(n.motion);
  states_.pop_back();
  return steps;
}

void Swf::Impl::RemoveLandmark(int64_t track_id) {
  const auto it = landmarks_.find(track_id);
  if (it == landmarks_.end()) return;
  for (Sighting& s : it->second->sightings) RemoveResidual(s.block);
  problem_->RemoveParameterBlock(it->second->inverse_depth);
  free_slots_.push_back(it->second->slot);
  landmarks_.erase(it);
}

void Swf::Impl::RemoveOldest() {
  State& o = *states_.front();
  State& next = *states_[1];
  std::vector<int64_t> anchored;
  for (const auto& [track, l] : landmarks_) {
    if (l->anchor_id == o.id) anchored.push_back(track);
  }
  // Sightings in o of landmarks anchored later (not made by this smoother) are dropped.
  for (const auto& [track, uv] : o.sightings) {
    const auto it = landmarks_.find(track);
    if (it == landmarks_.end() || it->second->anchor_id == o.id) continue;
    auto& ss = it->second->sightings;
    for (size_t k = 0; k < ss.size(); ++k) {
      if (ss[k].state_id != o.id) continue;
      RemoveResidual(ss[k].block);
      ss.erase(ss.begin() + k);
      break;
    }
  }
  std::unique_ptr<PriorFactor> new_prior;
  if (options_.marginalize) {
    std::vector<FactorRef> factors;
    if (prior_block_) factors.push_back({prior_.get(), nullptr, prior_->Blocks()});
    if (next.imu_block) {
      factors.push_back({next.imu.get(), nullptr, {o.pose, o.motion, next.pose, next.motion}});
    }
    std::vector<Variable> eliminated;
    for (int64_t track : anchored) {
      Landmark& l = *landmarks_[track];
      eliminated.push_back({l.inverse_depth, 3, false});
      for (const Sighting& s : l.sightings) {
        std::vector<double*> blocks;
        if (s.state_id == l.anchor_id) {
          blocks = {l.inverse_depth};
        } else {
          blocks = {o.pose, FindState(s.state_id)->pose, l.inverse_depth};
        }
        factors.push_back({s.cost.get(), loss_.get(), blocks});
      }
    }
    std::unordered_set<const double*> touched;
    for (const FactorRef& f : factors) touched.insert(f.blocks.begin(), f.blocks.end());
    std::vector<Variable> dense = {{o.pose, kPoseAmbient, true}, {o.motion, kMotionSize, false}};
    for (size_t i = 1; i < states_.size(); ++i) {
      if (touched.count(states_[i]->pose)) dense.push_back({states_[i]->pose, kPoseAmbient, true});
      if (touched.count(states_[i]->motion)) {
        dense.push_back({states_[i]->motion, kMotionSize, false});
      }
    }
    NormalEquations eq;
    if (BuildNormalEquations(factors, dense, eliminated, &eq) && dense.size() > 2) {
      const NormalEquations reduced = SchurComplement(eq, 2);
      if (reduced.H.allFinite() && reduced.b.allFinite()) {
        new_prior = PriorFactor::FromNormalEquations(reduced);
      }
    }
  }
  for (int64_t track : anchored) RemoveLandmark(track);
  SetPrior(nullptr);
  RemoveResidual(next.imu_block);
  next.imu_block = nullptr;
  next.imu.reset();
  for (auto it = pending_.begin(); it != pending_.end();) {
    auto& v = it->second;
    v.erase(std::remove_if(v.begin(), v.end(),
                           [&](const PendingSighting& p) { return p.state_id == o.id; }),
            v.end());
    it = v.empty() ? pending_.erase(it) : std::next(it);
  }
  problem_->RemoveParameterBlock(o.pose);
  problem_->RemoveParameterBlock(o.motion);
  states_.pop_front();
  if (options_.marginalize) {
    SetPrior(std::move(new_prior));
  } else {
    problem_->SetParameterBlockConstant(states_.front()->pose);
  }
}

void Swf::Impl::AddState(int64_t t_ns, std::vector<ImuStep> steps) {
  State& prev = *states_.back();
  const std::vector<ImuStep> more = StepsBetween(imu_, integrated_until_ns_, t_ns);
  steps.insert(steps.end(), more.begin(), more.end());
  const core::NavState x_prev = prev.Nav();
  ImuPreintegration preintegration(x_prev.b_g, x_prev.b_a, sensors_.imu);
  preintegration.Integrate(steps);
  auto s = std::make_unique<State>();
  s->id = next_state_id_++;
  s->t_ns = t_ns;
  core::NavState x = preintegration.Predict(x_prev, sensors_.gravity_s);
  x.t_ns = t_ns;
  s->Set(x);
  problem_->AddParameterBlock(s->pose, kPoseAmbient, &manifold_);
  problem_->AddParameterBlock(s->motion, kMotionSize);
  s->imu = std::make_unique<ImuFactor>(preintegration, sensors_.gravity_s);
  s->imu_block =
      problem_->AddResidualBlock(s->imu.get(), nullptr, prev.pose, prev.motion, s->pose, s->motion);
  states_.push_back(std::move(s));
  integrated_until_ns_ = t_ns;
  // Keep the sample active at t_ns and the later ones.
  size_t keep = 0;
  while (keep + 1 < imu_.size() && imu_[keep + 1].t_ns <= t_ns) ++keep;
  imu_.erase(imu_.begin(), imu_.begin() + keep);
}

double Swf::Impl::SquaredResidual(const Sighting& s, const Landmark& l, bool* ok) {
  Vec2 r;
  if (s.state_id == l.anchor_id) {
    const double* params[1] = {l.inverse_depth};
    *ok = s.cost->Evaluate(params, r.data(), nullptr);
  } else {
    const double* params[3] = {FindState(l.anchor_id)->pose, FindState(s.state_id)->pose,
                               l.inverse_depth};
    *ok = s.cost->Evaluate(params, r.data(), nullptr);
  }
  *ok = *ok && r.allFinite();
  return r.squaredNorm();
}

bool Swf::Impl::AddSighting(Landmark* l, int64_t state_id, const Vec2& uv) {
  Sighting s;
  s.state_id = state_id;
  if (state_id == l->anchor_id) {
    s.cost =
        std::make_unique<AnchorReprojectionFactor>(uv, sensors_.assumed_sigma_px, &sensors_.camera);
  } else {
    s.cost = std::make_unique<ReprojectionFactor>(uv, sensors_.assumed_sigma_px, &sensors_.camera,
                                                  sensors_.g_bc);
  }
  bool ok = false;
  SquaredResidual(s, *l, &ok);
  if (!ok) return false;
  if (state_id == l->anchor_id) {
    s.block = problem_->AddResidualBlock(s.cost.get(), loss_.get(), l->inverse_depth);
  } else {
    s.block = problem_->AddResidualBlock(s.cost.get(), loss_.get(), FindState(l->anchor_id)->pose,
                                         FindState(state_id)->pose, l->inverse_depth);
  }
  l->sightings.push_back(std::move(s));
  return true;
}

void Swf::Impl::AddSightings(const core::FeatureFrame& f) {
  State& n = *states_.back();
  n.has_frame = true;
  for (const core::FeatureObservation& o : f.features) {
    if (!n.sightings.emplace(o.track_id, o.uv).second) continue;  // a repeated track id
    if (ended_.count(o.track_id)) continue;
    const auto it = landmarks_.find(o.track_id);
    if (it != landmarks_.end()) {
      AddSighting(it->second.get(), n.id, o.uv);
    } else {
      pending_[o.track_id].push_back({n.id, o.uv});
    }
  }
  // Tracks the frame no longer has have ended: the tracker never reuses their ids.
  for (auto it = pending_.begin(); it != pending_.end();) {
    it = n.sightings.count(it->first) ? std::next(it) : pending_.erase(it);
  }
}

void Swf::Impl::TriangulateNew() {
  if (static_cast<int>(landmarks_.size()) >= options_.max_landmarks) return;
  std::vector<std::pair<size_t, int64_t>> candidates;  // (-views, track) sorted: longest first
  for (const auto& [track, sightings] : pending_) {
    if (static_cast<int>(sightings.size()) >= options_.min_track_views) {
      candidates.emplace_back(sightings.size(), track);
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  for (const auto& [views, track] : candidates) {
    if (static_cast<int>(landmarks_.size()) >= options_.max_landmarks) break;
    const std::vector<PendingSighting>& pending = pending_[track];
    std::vector<Observation> observations;
    for (const PendingSighting& p : pending) {
      observations.push_back({GetPose(FindState(p.state_id)->pose) * sensors_.g_bc, p.uv});
    }
    const TrackTriangulation t = TriangulateTrack(observations, sensors_.camera, triangulation_);
    if (!t.ok) continue;
    const RefinedPoint refined =
        RefineInverseDepth(observations, 0, t.X_s, sensors_.camera, sensors_.assumed_sigma_px, 5);
    const Vec3 inverse_depth = refined.converged
                                   ? refined.inverse_depth
                                   : PointToInverseDepth(observations[0].g_sc.Inverse() * t.X_s);
    if (!(inverse_depth.allFinite() && inverse_depth.z() >= 1.0 / options_.max_depth &&
          inverse_depth.z() <= 1.0 / options_.min_depth)) {
      continue;
    }
    auto l = std::make_unique<Landmark>();
    l->track_id = track;
    l->anchor_id = pending.front().state_id;
    double candidate[3];
    l->inverse_depth = candidate;
    Eigen::Map<Vec3>(l->inverse_depth) = inverse_depth;
    // Every sighting must be in front and pass the gate before the landmark enters.
    bool accepted = true;
    for (const PendingSighting& p : pending) {
      Sighting s;
      s.state_id = p.state_id;
      if (p.state_id == l->anchor_id) {
        s.cost = std::make_unique<AnchorReprojectionFactor>(p.uv, sensors_.assumed_sigma_px,
                                                            &sensors_.camera);
      } else {
        s.cost = std::make_unique<ReprojectionFactor>(p.uv, sensors_.assumed_sigma_px,
                                                      &sensors_.camera, sensors_.g_bc);
      }
      bool ok = false;
      const double r2 = SquaredResidual(s, *l, &ok);
      if (!ok || r2 > gate_) {
        accepted = false;
        break;
      }
    }
    if (!accepted || free_slots_.empty()) continue;
    l->slot = free_slots_.back();
    free_slots_.pop_back();
    l->inverse_depth = landmark_values_.data() + 3 * static_cast<size_t>(l->slot);
    std::copy_n(candidate, 3, l->inverse_depth);
    problem_->AddParameterBlock(l->inverse_depth, 3);
    for (const PendingSighting& p : pending) AddSighting(l.get(), p.state_id, p.uv);
    landmarks_.emplace(track, std::move(l));
    pending_.erase(track);
    ++stats_.features_initialized;
  }
}

void Swf::Impl::KeepSolveStart() {
  start_states_.resize(states_.size());
  for (size_t i = 0; i < states_.size(); ++i) {
    start_states_[i].first = states_[i]->id;
    std::copy_n(states_[i]->pose, kPoseAmbient, start_states_[i].second.begin());
    std::copy_n(states_[i]->motion, kMotionSize, start_states_[i].second.begin() + kPoseAmbient);
  }
  start_landmarks_.resize(landmarks_.size());
  size_t k = 0;
  for (const auto& [track, l] : landmarks_) {
    start_landmarks_[k].first = track;
    std::copy_n(l->inverse_depth, 3, start_landmarks_[k].second.begin());
    ++k;
  }
}

void Swf::Impl::RestoreSolveStart() {
  for (const auto& [id, values] : start_states_) {
    if (State* s = FindState(id)) {
      std::copy_n(values.begin(), kPoseAmbient, s->pose);
      std::copy_n(values.begin() + kPoseAmbient, kMotionSize, s->motion);
    }
  }
  for (const auto& [track, values] : start_landmarks_) {
    const auto it = landmarks_.find(track);
    if (it != landmarks_.end()) std::copy_n(values.begin(), 3, it->second->inverse_depth);
  }
}

int Swf::Impl::Solve() {
  KeepSolveStart();
  ceres::Solver::Options o;
  o.linear_solver_type =
      options_.linear_solver == "sparse-schur" ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.max_num_iterations = options_.max_iterations;
  o.function_tolerance = options_.function_tolerance;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  // Levenberg-Marquardt starts almost as Gauss-Newton. Its damping is diag(J^T J) / radius, and
  // the window is badly scaled: the stiff IMU factors make the diagonal large while the
  // window's common position and yaw are held only by the prior, so along those directions the
  // Jacobi-scaled curvature is ~1e-10 of the diagonal. Ceres' default start (1e4, growing 3x
  // per step) damped them away: the cost crept down and ~80 % of frames hit max_iterations
  // under-converged. From 1e12 the warm-started window converges in a few steps (the default
  // world's median frame: 2 iterations as solver.csv counts them at sigma_px = 0, 5 at 1, where
  // the cap of 10 was hit before); a step that fails still shrinks the radius as usual.
  o.initial_trust_region_radius = 1e12;
  // Landmarks are eliminated first (group 0), then the states in window order, one group per
  // block. A ceres::ParameterBlockOrdering keeps each group in a std::set<double*>, so within
  // a group the order is the address order: for the landmarks that is their slot order in one
  // array (landmark_values_), the same on any thread, and each state block has a group of its
  // own, so the whole elimination order depends only on the trial. Without it Ceres picks the
  // blocks to eliminate by a greedy independent set, which also took half the motion blocks:
  // e-blocks of mixed sizes, so its generic (not the 2x3x6-specialized) Schur eliminator ran.
  if (!landmarks_.empty()) {
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (const auto& [track, l] : landmarks_) ordering->AddElementToGroup(l->inverse_depth, 0);
    int group = 1;
    for (const auto& s : states_) {
      ordering->AddElementToGroup(s->pose, group++);
      ordering->AddElementToGroup(s->motion, group++);
    }
    o.linear_solver_ordering = ordering;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem_.get(), &summary);
  return summary.num_successful_steps + summary.num_unsuccessful_steps;
}

void Swf::Impl::Gate() {
  std::vector<int64_t> remove;
  for (auto& [track, l] : landmarks_) {
    bool ended = false;
    for (size_t k = 0; k < l->sightings.size();) {
      bool ok = false;
      const double r2 = SquaredResidual(l->sightings[k], *l, &ok);
      if (ok && r2 <= gate_) {
        ++k;
        continue;
      }
      RemoveResidual(l->sightings[k].block);
      l->sightings.erase(l->sightings.begin() + k);
      ++stats_.gating_rejections;
      ended = true;
    }
    if (ended) ended_.insert(track);
    const double rho = l->inverse_depth[2];
    if (l->sightings.size() < 2 || !(rho > 0.5 / options_.max_depth)) remove.push_back(track);
  }
  for (int64_t track : remove) RemoveLandmark(track);
}

void Swf::Impl::Relinearize() {
  for (size_t i = 1; i < states_.size(); ++i) {
    State& s = *states_[i];
    if (!s.imu) continue;
    const State& prev = *states_[i - 1];
    const Eigen::Map<const Vec3> b_g(prev.motion + 3), b_a(prev.motion + 6);
    const ImuPreintegration& p = s.imu->preintegration();
    if ((b_g - p.b_g0()).norm() <= options_.reintegrate_gyro_bias &&
        (b_a - p.b_a0()).norm() <= options_.reintegrate_accel_bias) {
      continue;
    }
    ImuPreintegration q = p;
    q.Reintegrate(b_g, b_a);
    RemoveResidual(s.imu_block);
    s.imu = std::make_unique<ImuFactor>(q, sensors_.gravity_s);
    s.imu_block = problem_->AddResidualBlock(s.imu.get(), nullptr, states_[i - 1]->pose,
                                             states_[i - 1]->motion, s.pose, s.motion);
  }
}

std::vector<FactorRef> Swf::Impl::AllFactors() {
  std::vector<FactorRef> factors;
  if (prior_block_) factors.push_back({prior_.get(), nullptr, prior_->Blocks()});
  for (size_t i = 1; i < states_.size(); ++i) {
    State& s = *states_[i];
    if (s.imu_block) {
      factors.push_back(
          {s.imu.get(), nullptr, {states_[i - 1]->pose, states_[i - 1]->motion, s.pose, s.motion}});
    }
  }
  std::unordered_map<int64_t, double*> pose_of;
  for (const auto& s : states_) pose_of[s->id] = s->pose;
  for (const auto& [track, l] : landmarks_) {
    for (const Sighting& s : l->sightings) {
      if (s.state_id == l->anchor_id) {
        factors.push_back({s.cost.get(), loss_.get(), {l->inverse_depth}});
      } else {
        factors.push_back({s.cost.get(),
                           loss_.get(),
                           {pose_of[l->anchor_id], pose_of[s.state_id], l->inverse_depth}});
      }
    }
  }
  return factors;
}

void Swf::Impl::UpdateLatest() {
  const State& n = *states_.back();
  latest_.x = n.Nav();
  std::vector<Variable> dense, eliminated;
  for (const auto& s : states_) {
    if (!problem_->IsParameterBlockConstant(s->pose))
      dense.push_back({s->pose, kPoseAmbient, true});
    dense.push_back({s->motion, kMotionSize, false});
  }
  for (const auto& [track, l] : landmarks_) eliminated.push_back({l->inverse_depth, 3, false});
  NormalEquations eq;
  latest_.P.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (!BuildNormalEquations(AllFactors(), dense, eliminated, &eq) || !eq.H.allFinite()) return;
  // Covariance of the last 15 tangent dimensions (the newest pose and motion): the matching
  // block of H^-1 after Jacobi scaling. With Hs = L L^T (L lower triangular), L^-1 is lower
  // triangular too, so that block of Hs^-1 = L^-T L^-1 is (L_nn L_nn^T)^-1 with L_nn the last
  // 15x15 block of L. An LDL^T solve when Hs is not numerically positive definite.
  const int dim = eq.Dim();
  constexpr int kN = core::kNavDim;
  Eigen::VectorXd d(dim);
  for (int i = 0; i < dim; ++i) d(i) = eq.H(i, i) > 0 ? 1.0 / std::sqrt(eq.H(i, i)) : 1.0;
  const Eigen::MatrixXd Hs = d.asDiagonal() * eq.H * d.asDiagonal();
  core::NavCovariance X_nn;
  const Eigen::LLT<Eigen::MatrixXd> llt(Hs);
  if (llt.info() == Eigen::Success) {
    const core::NavCovariance L_nn = llt.matrixLLT().bottomRightCorner<kN, kN>();
    const core::NavCovariance L_inv =
        L_nn.triangularView<Eigen::Lower>().solve(core::NavCovariance::Identity());
    X_nn = L_inv.transpose() * L_inv;
  } else {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Hs);
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(dim, kN);
    E.bottomRows(kN).setIdentity();
    X_nn = ldlt.solve(E).bottomRows(kN);
  }
  const Eigen::VectorXd d_n = d.tail(kN);
  const core::NavCovariance P = d_n.asDiagonal() * X_nn * d_n.asDiagonal();
  latest_.P = 0.5 * (P + P.transpose());
}

void Swf::Impl::DecideKeyframe() {
  State& n = *states_.back();
  n.keyframe = true;
  if (options_.min_keyframe_parallax_px <= 0.0 || states_.size() < 2) return;
  const State& p = *states_[states_.size() - 2];
  if (core::ToSeconds(n.t_ns - p.t_ns) >= options_.max_keyframe_interval_s) return;
  const core::Pose g_sc_n = GetPose(n.pose) * sensors_.g_bc;
  const core::Pose g_sc_p = GetPose(p.pose) * sensors_.g_bc;
  const core::Mat3 R_np = g_sc_n.R.transpose() * g_sc_p.R;
  double sum = 0.0;
  int shared = 0;
  for (const auto& [track, uv_n] : n.sightings) {
    const auto it = p.sightings.find(track);
    if (it == p.sightings.end()) continue;
    const Vec3 f_n = R_np * sensors_.camera.Unproject(it->second);
    if (!(f_n.z() > 0)) continue;
    sum += (uv_n - sensors_.camera.Project(f_n)).norm();
    ++shared;
  }
  if (shared < options_.min_keyframe_tracks) return;
  n.keyframe = sum / shared >= options_.min_keyframe_parallax_px;
}

void Swf::Impl::AddFrame(const core::FeatureFrame& f) {
  const auto start = Clock::now();
  State* newest = states_.back().get();
  const bool attach = !newest->has_frame && f.t_ns == newest->t_ns;
  if (!attach && f.t_ns <= newest->t_ns) return;  // out of order or repeated: ignored
  if (!attach) {
    std::vector<ImuStep> merged;
    if (states_.size() >= 2 && !newest->keyframe && !InPrior(*newest)) merged = DropNewest();
    while (static_cast<int>(states_.size()) >= options_.window_size) RemoveOldest();
    AddState(f.t_ns, std::move(merged));
  }
  AddSightings(f);
  TriangulateNew();
  const auto solve_start = Clock::now();
  const int iterations = Solve();
  const double solve_time = Seconds(solve_start);
  Gate();
  Relinearize();
  UpdateLatest();
  DecideKeyframe();

  ++stats_.frames;
  stats_.features_in_state = static_cast<int>(landmarks_.size());
  stats_.features_in_state_sum += stats_.features_in_state;
  stats_.solver_iterations += iterations;
  const double frame_time = Seconds(start);
  stats_.update_time_s += frame_time;
  SolverFrameLog log;
  log.t_ns = f.t_ns;
  log.iterations = iterations;
  log.solve_time_s = solve_time;
  log.frame_time_s = frame_time;
  log.window_states = static_cast<int>(states_.size());
  log.landmarks = stats_.features_in_state;
  log.residual_blocks = problem_->NumResidualBlocks();
  stats_.solver_log.push_back(log);
}

Swf::Swf(const SensorModel& sensors, const SwfOptions& options)
    : impl_(std::make_unique<Impl>(sensors, options)) {
  impl_->Initialize(core::NavState(), core::NavCovariance::Identity());
}

Swf::~Swf() = default;

void Swf::Initialize(const core::NavState& x0, const core::NavCovariance& P0) {
  order_.Start(x0.t_ns);
  impl_->Initialize(x0, P0);
}

void Swf::AddImu(const core::ImuSample& s) {
  const auto start = Clock::now();
  order_.Imu(s.t_ns);
  impl_->AddImu(s);
  impl_->stats_.propagate_time_s += Seconds(start);
}

void Swf::AddFrame(const core::FeatureFrame& f) {
  if (order_.Take(f.t_ns)) impl_->AddFrame(f);
}

core::NavEstimate Swf::Latest() const { return impl_->latest_; }

EstimatorStats Swf::Stats() const { return impl_->stats_; }

int Swf::WindowStates() const { return static_cast<int>(impl_->states_.size()); }

int Swf::WindowLandmarks() const { return static_cast<int>(impl_->landmarks_.size()); }

int Swf::SolveLastWindowAgain() {
  impl_->RestoreSolveStart();
  return impl_->Solve();
}

}  // namespace viomc::estimators::swf
