#include "estimators/swf/swf.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <unordered_set>

#include "core/time.h"
#include "core/validation.h"
#include "estimators/factors/imu_factor.h"
#include "estimators/factors/imu_preintegration.h"
#include "estimators/factors/normal_equations.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/prior_factor.h"
#include "estimators/factors/schur_complement.h"
#include "estimators/swf/frame_rules.h"
#include "estimators/swf/marginalization.h"
#include "estimators/swf/window.h"
#include "estimators/track_gate.h"
#include "estimators/triangulation.h"

namespace viomc::estimators::swf {

namespace {

using Clock = std::chrono::steady_clock;
using core::Vec3;
using factors::FactorRef;
using factors::ImuFactor;
using factors::ImuPreintegration;
using factors::ImuStep;
using factors::kMotionSize;
using factors::kPoseAmbient;
using factors::NormalEquations;
using factors::PriorFactor;
using factors::Variable;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

class Swf::Impl {
 public:
  Impl(const SensorModel& sensors, const SwfOptions& options)
      : sensors_(sensors), options_(options) {
    if (options_.loss == Loss::kHuber) {
      loss_ = std::make_unique<ceres::HuberLoss>(options_.loss_scale);
    } else if (options_.loss == Loss::kCauchy) {
      loss_ = std::make_unique<ceres::CauchyLoss>(options_.loss_scale);
    }
    triangulation_ = EstimatorTriangulationOptions(options_.min_parallax_deg, options_.min_depth,
                                                   options_.max_depth, sensors_.assumed_sigma_px,
                                                   sensors_.camera.fx);
    gate_ = SightingGate(options_.gate_probability);
    window_ = std::make_unique<Window>(
        sensors_, loss_.get(), options_.max_landmarks * (options_.free_ended_landmarks ? 2 : 1));
    window_->set_fixed_anchors(options_.landmarks_in_prior);
  }

  void Initialize(const core::NavState& x0, const core::NavCovariance& P0);
  void AddImu(const core::ImuSample& s);
  void AddFrame(const core::FeatureFrame& f);

  core::NavEstimate latest_;
  EstimatorStats stats_;
  std::unique_ptr<Window> window_;

 private:
  void RemoveOldest();
  /// Marginalizes into the prior every non-keyframe state at least non_keyframe_lag states
  /// behind the newest (landmarks in the prior; marginalization.h).
  void MarginalizeNonKeyframes();
  void ReanchorLeaving();
  std::unique_ptr<PriorFactor> MarginalizeOldest();
  void AddState(int64_t t_ns, std::vector<ImuStep> steps);
  void TriangulateNew();
  /// The landmarks that count against max_landmarks: all, or with free_ended_landmarks the
  /// tracked ones.
  int CountedLandmarks() const;
  int Solve();
  void KeepSolveStart();
  void RestoreSolveStart();
  void Gate();
  void Relinearize();
  void UpdateLatest();
  void DecideKeyframe();

  SensorModel sensors_;
  SwfOptions options_;
  TriangulationOptions triangulation_;
  double gate_ = INFINITY;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::vector<core::ImuSample> imu_;  ///< samples from the newest state (or dropped one) on
  int64_t integrated_until_ns_ = 0;   ///< time of the newest state created
  /// The values the last solve started from (for Swf::SolveLastWindowAgain).
  std::vector<std::pair<int64_t, std::array<double, kPoseAmbient + kMotionSize>>> start_states_;
  std::vector<std::pair<int64_t, std::array<double, 3>>> start_landmarks_;  ///< by track id

  friend class Swf;
};

void Swf::Impl::Initialize(const core::NavState& x0, const core::NavCovariance& P0) {
  window_->Reset(x0);
  imu_.clear();
  integrated_until_ns_ = x0.t_ns;
  // The start prior: information P0^-1 about x0, as normal equations with b = 0.
  State& s = *window_->states().front();
  NormalEquations eq;
  eq.variables = {s.PoseVariable(), s.MotionVariable()};
  eq.offsets = {0, 6};
  eq.H = factors::ScaledPseudoInverse(0.5 * (P0 + P0.transpose()));
  eq.b = Eigen::VectorXd::Zero(core::kNavDim);
  window_->SetPrior(PriorFactor::FromNormalEquations(eq));
  latest_.x = x0;
  latest_.P = P0;
}

void Swf::Impl::AddImu(const core::ImuSample& s) { imu_.push_back(s); }

void Swf::Impl::RemoveOldest() {
  if (options_.landmarks_in_prior) {
    Marginalized m = MarginalizeOldestKeepingLandmarks(
        window_.get(), options_.first_estimate_jacobians, options_.first_estimate_landmarks,
        options_.transport_null_space);
    window_->RemoveOldest(&m.eliminated);
    window_->SetPrior(std::move(m.prior));
    return;
  }
  std::unique_ptr<PriorFactor> new_prior;
  if (options_.reanchor_landmarks) ReanchorLeaving();  // (not with landmarks_in_prior: above)
  if (options_.marginalize) new_prior = MarginalizeOldest();
  window_->RemoveOldest();
  if (options_.marginalize) {
    window_->SetPrior(std::move(new_prior));
  } else {
    window_->problem().SetParameterBlockConstant(window_->states().front()->pose);
  }
}

void Swf::Impl::MarginalizeNonKeyframes() {
  const auto& states = window_->states();
  for (size_t i = 1; i + options_.non_keyframe_lag < states.size();) {
    if (states[i]->keyframe) {
      ++i;
      continue;
    }
    if (options_.non_keyframe_prior_landmarks_only) {
      // Its sightings of landmarks not yet in the prior are dropped, as Window::DropNewest
      // drops them (with a landmark left with fewer than two sightings).
      const State& n = *states[i];
      std::vector<int64_t> young;
      for (const auto& [track, l] : window_->landmarks()) {
        if (!window_->InPrior(*l)) young.push_back(track);
      }
      for (int64_t track : young) {
        Landmark* l = window_->landmarks().at(track).get();
        const size_t before = l->sightings.size();
        window_->RemoveSightingIn(l, n.id);
        if (l->sightings.size() < before && l->sightings.size() < 2) {
          window_->RemoveLandmark(track);
        }
      }
    }
    Marginalized m = MarginalizeStateKeepingLandmarks(
        window_.get(), i, options_.first_estimate_jacobians, options_.first_estimate_landmarks,
        options_.transport_null_space);
    window_->RemoveState(i, m.eliminated);
    window_->SetPrior(std::move(m.prior));
  }
}

void Swf::Impl::ReanchorLeaving() {
  const State& o = *window_->states().front();
  const core::Pose g_sc_o = factors::GetPose(o.pose) * sensors_.g_bc;
  for (int64_t track : window_->AnchoredIn(o.id)) {
    if (!window_->Tracked(track)) continue;
    Landmark* l = window_->landmarks().at(track).get();
    int64_t next = -1;
    int others = 0;
    for (const Sighting& s : l->sightings) {
      if (s.state_id == o.id) continue;
      ++others;
      if (next < 0 || s.state_id < next) next = s.state_id;
    }
    if (others < 2) continue;
    const State& a = *window_->FindState(next);
    const Vec3 X_s = InverseDepthToPoint(Eigen::Map<const Vec3>(l->inverse_depth), g_sc_o);
    const Vec3 X_a = (factors::GetPose(a.pose) * sensors_.g_bc).Inverse() * X_s;
    if (!(X_a.z() > 0)) continue;
    const Vec3 inverse_depth = PointToInverseDepth(X_a);
    if (!inverse_depth.allFinite()) continue;
    window_->RemoveSightingIn(l, o.id);
    window_->Reanchor(track, a.id, inverse_depth);
  }
}

std::unique_ptr<PriorFactor> Swf::Impl::MarginalizeOldest() {
  const auto& states = window_->states();
  State& o = *states.front();
  std::vector<FactorRef> factors;
  window_->AppendPrior(&factors);
  window_->AppendImu(1, &factors);
  std::vector<Variable> eliminated;
  for (int64_t track : window_->AnchoredIn(o.id)) {
    const Landmark& l = *window_->landmarks().at(track);
    eliminated.push_back(l.Variable());
    for (const Sighting& s : l.sightings) factors.push_back(window_->SightingFactor(s));
  }
  std::unordered_set<const double*> touched;
  for (const FactorRef& f : factors) touched.insert(f.blocks.begin(), f.blocks.end());
  std::vector<Variable> dense = {o.PoseVariable(), o.MotionVariable()};
  for (size_t i = 1; i < states.size(); ++i) {
    if (touched.count(states[i]->pose)) dense.push_back(states[i]->PoseVariable());
    if (touched.count(states[i]->motion)) dense.push_back(states[i]->MotionVariable());
  }
  NormalEquations eq;
  if (!factors::BuildNormalEquations(factors, dense, eliminated, &eq) || dense.size() <= 2) {
    return nullptr;
  }
  const NormalEquations reduced = factors::SchurComplement(eq, 2);
  if (!reduced.H.allFinite() || !reduced.b.allFinite()) return nullptr;
  return PriorFactor::FromNormalEquations(reduced);
}

void Swf::Impl::AddState(int64_t t_ns, std::vector<ImuStep> steps) {
  const std::vector<ImuStep> more = factors::StepsBetween(imu_, integrated_until_ns_, t_ns);
  steps.insert(steps.end(), more.begin(), more.end());
  const core::NavState x_prev = window_->states().back()->Nav();
  ImuPreintegration preintegration(x_prev.b_g, x_prev.b_a, sensors_.imu,
                                   options_.preintegrate_bias_walk);
  preintegration.Integrate(steps);
  core::NavState x = preintegration.Predict(x_prev, sensors_.gravity_s);
  x.t_ns = t_ns;
  window_->AddState(t_ns, x, std::make_unique<ImuFactor>(preintegration, sensors_.gravity_s));
  integrated_until_ns_ = t_ns;
  // Keep the sample active at t_ns and the later ones.
  size_t keep = 0;
  while (keep + 1 < imu_.size() && imu_[keep + 1].t_ns <= t_ns) ++keep;
  imu_.erase(imu_.begin(), imu_.begin() + keep);
}

int Swf::Impl::CountedLandmarks() const {
  if (!options_.free_ended_landmarks) return static_cast<int>(window_->landmarks().size());
  int tracked = 0;
  for (const auto& [track, l] : window_->landmarks()) tracked += window_->Tracked(track);
  return tracked;
}

void Swf::Impl::TriangulateNew() {
  if (CountedLandmarks() >= options_.max_landmarks) return;
  std::vector<std::pair<size_t, int64_t>> candidates;  // (-views, track) sorted: longest first
  for (const auto& [track, sightings] : window_->pending()) {
    if (static_cast<int>(sightings.size()) >= options_.min_track_views) {
      candidates.emplace_back(sightings.size(), track);
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  for (const auto& [views, track] : candidates) {
    if (CountedLandmarks() >= options_.max_landmarks) break;
    const std::vector<PendingSighting>& pending = window_->pending().at(track);
    std::vector<Observation> observations;
    for (const PendingSighting& p : pending) {
      observations.push_back(
          {factors::GetPose(window_->FindState(p.state_id)->pose) * sensors_.g_bc, p.uv});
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
    window_->AnchorAt(l.get(), pending.front().state_id);
    double candidate[3];
    l->inverse_depth = candidate;
    Eigen::Map<Vec3>(l->inverse_depth) = inverse_depth;
    // Every sighting must be in front and pass the gate before the landmark enters.
    bool accepted = true;
    for (const PendingSighting& p : pending) {
      bool ok = false;
      const double r2 = window_->SquaredResidual(window_->MakeSighting(*l, p.state_id, p.uv), &ok);
      if (!ok || r2 > gate_) {
        accepted = false;
        break;
      }
    }
    if (!accepted || !window_->AddLandmark(std::move(l))) continue;
    ++stats_.features_initialized;
  }
}

void Swf::Impl::KeepSolveStart() {
  const auto& states = window_->states();
  start_states_.resize(states.size());
  for (size_t i = 0; i < states.size(); ++i) {
    start_states_[i].first = states[i]->id;
    std::copy_n(states[i]->pose, kPoseAmbient, start_states_[i].second.begin());
    std::copy_n(states[i]->motion, kMotionSize, start_states_[i].second.begin() + kPoseAmbient);
  }
  start_landmarks_.resize(window_->landmarks().size());
  size_t k = 0;
  for (const auto& [track, l] : window_->landmarks()) {
    start_landmarks_[k].first = track;
    std::copy_n(l->inverse_depth, 3, start_landmarks_[k].second.begin());
    ++k;
  }
}

void Swf::Impl::RestoreSolveStart() {
  for (const auto& [id, values] : start_states_) {
    if (State* s = window_->FindState(id)) {
      std::copy_n(values.begin(), kPoseAmbient, s->pose);
      std::copy_n(values.begin() + kPoseAmbient, kMotionSize, s->motion);
    }
  }
  for (const auto& [track, values] : start_landmarks_) {
    const auto it = window_->landmarks().find(track);
    if (it != window_->landmarks().end()) std::copy_n(values.begin(), 3, it->second->inverse_depth);
  }
}

int Swf::Impl::Solve() {
  KeepSolveStart();
  ceres::Solver::Options o;
  o.linear_solver_type = options_.linear_solver == LinearSolver::kSparseSchur ? ceres::SPARSE_SCHUR
                                                                              : ceres::DENSE_SCHUR;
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
  // array (Window::landmark_values_), the same on any thread, and each state block has a group of
  // its own, so the whole elimination order depends only on the trial. Without it Ceres picks the
  // blocks to eliminate by a greedy independent set, which also took half the motion blocks:
  // e-blocks of mixed sizes, so its generic (not the 2x3x6-specialized) Schur eliminator ran.
  if (!window_->landmarks().empty()) {
    // Landmarks in the prior (landmarks_in_prior) are coupled by it, so they are not an
    // independent set: they follow the states, each in a group of its own, in slot order.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    std::vector<double*> in_prior;
    for (const auto& [track, l] : window_->landmarks()) {
      if (window_->InPrior(*l)) {
        in_prior.push_back(l->inverse_depth);
      } else {
        ordering->AddElementToGroup(l->inverse_depth, 0);
      }
    }
    std::sort(in_prior.begin(), in_prior.end());
    int group = 1;
    for (const auto& s : window_->states()) {
      ordering->AddElementToGroup(s->pose, group++);
      ordering->AddElementToGroup(s->motion, group++);
    }
    for (double* values : in_prior) ordering->AddElementToGroup(values, group++);
    o.linear_solver_ordering = ordering;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(o, &window_->problem(), &summary);
  return summary.num_successful_steps + summary.num_unsuccessful_steps;
}

void Swf::Impl::Gate() {
  std::vector<int64_t> remove;
  for (const auto& [track, l] : window_->landmarks()) {
    bool rejected = false;
    for (size_t k = 0; k < l->sightings.size();) {
      bool ok = false;
      const double r2 = window_->SquaredResidual(l->sightings[k], &ok);
      if (ok && r2 <= gate_) {
        ++k;
        continue;
      }
      window_->RemoveSighting(l.get(), k);
      ++stats_.gating_rejections;
      rejected = true;
    }
    if (GateEndsTrack(rejected, options_.gate_frames_to_end_track, &l->rejected_frames)) {
      window_->EndTrack(track);
    }
    const double rho = l->inverse_depth[2];
    if ((l->sightings.size() < 2 || !(rho > 0.5 / options_.max_depth)) && !window_->InPrior(*l)) {
      remove.push_back(track);
    }
  }
  for (int64_t track : remove) window_->RemoveLandmark(track);
}

void Swf::Impl::Relinearize() {
  const auto& states = window_->states();
  for (size_t i = 1; i < states.size(); ++i) {
    const State& s = *states[i];
    if (!s.imu) continue;
    const State& prev = *states[i - 1];
    const Eigen::Map<const Vec3> b_g(prev.motion + 3), b_a(prev.motion + 6);
    const ImuPreintegration& p = s.imu->preintegration();
    if ((b_g - p.b_g0()).norm() <= options_.reintegrate_gyro_bias &&
        (b_a - p.b_a0()).norm() <= options_.reintegrate_accel_bias) {
      continue;
    }
    ImuPreintegration q = p;
    q.Reintegrate(b_g, b_a);
    window_->SetImu(i, std::make_unique<ImuFactor>(q, sensors_.gravity_s));
  }
}

void Swf::Impl::UpdateLatest() {
  const auto& states = window_->states();
  latest_.x = states.back()->Nav();
  std::vector<Variable> dense, eliminated;
  // Landmarks in the prior are coupled by it: dense, first (the newest state stays last).
  for (const auto& [track, l] : window_->landmarks()) {
    if (window_->InPrior(*l)) dense.push_back(l->Variable());
  }
  for (const auto& s : states) {
    if (!window_->problem().IsParameterBlockConstant(s->pose)) dense.push_back(s->PoseVariable());
    dense.push_back(s->MotionVariable());
  }
  for (const auto& [track, l] : window_->landmarks()) {
    if (!window_->InPrior(*l)) eliminated.push_back(l->Variable());
  }
  NormalEquations eq;
  latest_.P.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (!factors::BuildNormalEquations(window_->AllFactors(), dense, eliminated, &eq) ||
      !eq.H.allFinite()) {
    return;
  }
  // Covariance of the last 15 tangent dimensions (the newest pose and motion): the matching
  // block of H^-1 after Jacobi scaling. With Hs = L L^T (L lower triangular), L^-1 is lower
  // triangular too, so that block of Hs^-1 = L^-T L^-1 is (L_nn L_nn^T)^-1 with L_nn the last
  // 15x15 block of L. An LDL^T solve when Hs is not numerically positive definite.
  const int dim = eq.Dim();
  constexpr int kN = core::kNavDim;
  const Eigen::VectorXd d = factors::JacobiScaling(eq.H);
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
  const auto& states = window_->states();
  State& n = *states.back();
  n.keyframe = true;
  if (options_.min_keyframe_parallax_px <= 0.0 || states.size() < 2) return;
  // Against the newest keyframe before it: the previous state, but with non-keyframes waiting
  // to be marginalized (non_keyframe_lag > 1) the newest earlier state that is a keyframe.
  size_t previous = states.size() - 2;
  if (options_.marginalize_non_keyframes) {
    while (previous > 0 && !states[previous]->keyframe) --previous;
  }
  const State& p = *states[previous];
  if (core::ToSeconds(n.t_ns - p.t_ns) >= options_.max_keyframe_interval_s) return;
  const core::Pose g_sc_n = factors::GetPose(n.pose) * sensors_.g_bc;
  const core::Pose g_sc_p = factors::GetPose(p.pose) * sensors_.g_bc;
  const KeyframeParallax parallax =
      MeanCompensatedParallax(g_sc_p, g_sc_n, p.sightings, n.sightings, sensors_.camera);
  if (parallax.shared < options_.min_keyframe_tracks) return;
  n.keyframe = parallax.mean_px >= options_.min_keyframe_parallax_px;
}

void Swf::Impl::AddFrame(const core::FeatureFrame& f) {
  const auto start = Clock::now();
  State* newest = window_->states().back().get();
  const bool attach = !newest->has_frame && f.t_ns == newest->t_ns;
  if (!attach && f.t_ns <= newest->t_ns) return;  // out of order or repeated: ignored
  // With marginalize_non_keyframes a non-keyframe stays for non_keyframe_lag more frames'
  // solves and is marginalized after the last of them (so the window holds up to that many
  // states more meanwhile).
  if (!attach) {
    std::vector<ImuStep> merged;
    int waiting = 0;
    if (options_.marginalize_non_keyframes) {
      for (const auto& s : window_->states()) waiting += !s->keyframe;
    } else if (window_->states().size() >= 2 && !newest->keyframe &&
               !window_->InPrior(*newest)) {
      merged = window_->DropNewest();
    }
    while (static_cast<int>(window_->states().size()) - waiting >= options_.window_size) {
      RemoveOldest();
    }
    AddState(f.t_ns, std::move(merged));
  }
  window_->AddSightings(f);
  TriangulateNew();
  const auto solve_start = Clock::now();
  const int iterations = Solve();
  const double solve_time = Seconds(solve_start);
  Gate();
  if (options_.marginalize_non_keyframes) MarginalizeNonKeyframes();
  Relinearize();
  UpdateLatest();
  DecideKeyframe();

  ++stats_.frames;
  stats_.features_in_state = static_cast<int>(window_->landmarks().size());
  stats_.features_in_state_sum += stats_.features_in_state;
  stats_.solver_iterations += iterations;
  const double frame_time = Seconds(start);
  stats_.update_time_s += frame_time;
  SolverFrameLog log;
  log.t_ns = f.t_ns;
  log.iterations = iterations;
  log.solve_time_s = solve_time;
  log.frame_time_s = frame_time;
  log.window_states = static_cast<int>(window_->states().size());
  log.landmarks = stats_.features_in_state;
  log.residual_blocks = window_->problem().NumResidualBlocks();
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

int Swf::WindowStates() const { return static_cast<int>(impl_->window_->states().size()); }

int Swf::WindowLandmarks() const { return static_cast<int>(impl_->window_->landmarks().size()); }

bool Swf::LandmarkTracked(int64_t track_id) const {
  const Window& w = *impl_->window_;
  return w.landmarks().count(track_id) && w.Tracked(track_id);
}

int Swf::SolveLastWindowAgain() {
  impl_->RestoreSolveStart();
  return impl_->Solve();
}

}  // namespace viomc::estimators::swf
