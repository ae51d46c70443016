#include "estimators/swf/window.h"

#include <algorithm>
#include <iterator>

#include "estimators/factors/reprojection_factor.h"

namespace viomc::estimators::swf {

using core::Vec2;
using core::Vec3;
using factors::FactorRef;
using factors::kMotionSize;
using factors::kPoseAmbient;

core::NavState State::Nav() const {
  const core::Pose g = factors::GetPose(pose);
  core::NavState x;
  x.t_ns = t_ns;
  x.R_sb = g.R;
  x.T_sb = g.T;
  x.V_sb = Eigen::Map<const Vec3>(motion);
  x.b_g = Eigen::Map<const Vec3>(motion + 3);
  x.b_a = Eigen::Map<const Vec3>(motion + 6);
  return x;
}

void State::Set(const core::NavState& x) {
  factors::SetPose(x.R_sb, x.T_sb, pose);
  Eigen::Map<Vec3> motion_out(motion);
  motion_out = x.V_sb;
  Eigen::Map<Vec3>(motion + 3) = x.b_g;
  Eigen::Map<Vec3>(motion + 6) = x.b_a;
}

Window::Window(const SensorModel& sensors, ceres::LossFunction* loss, int slots)
    : sensors_(sensors), loss_(loss) {
  landmark_values_.assign(3 * static_cast<size_t>(slots), 0.0);
}

void Window::Reset(const core::NavState& x0) {
  landmarks_.clear();
  free_slots_.clear();
  for (int k = static_cast<int>(landmark_values_.size() / 3) - 1; k >= 0; --k) {
    free_slots_.push_back(k);
  }
  states_.clear();
  prior_.reset();
  prior_pieces_.clear();
  prior_blocks_.clear();
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;
  problem_ = std::make_unique<ceres::Problem>(po);
  pending_.clear();
  ended_.clear();
  next_state_id_ = 0;

  auto s = std::make_unique<State>();
  s->id = next_state_id_++;
  s->t_ns = x0.t_ns;
  s->Set(x0);
  problem_->AddParameterBlock(s->pose, kPoseAmbient, &manifold_);
  problem_->AddParameterBlock(s->motion, kMotionSize);
  states_.push_back(std::move(s));
}

State* Window::FindState(int64_t id) {
  for (auto& s : states_) {
    if (s->id == id) return s.get();
  }
  return nullptr;
}

void Window::AddState(int64_t t_ns, const core::NavState& x,
                      std::unique_ptr<factors::ImuFactor> imu) {
  auto s = std::make_unique<State>();
  s->id = next_state_id_++;
  s->t_ns = t_ns;
  s->Set(x);
  problem_->AddParameterBlock(s->pose, kPoseAmbient, &manifold_);
  problem_->AddParameterBlock(s->motion, kMotionSize);
  states_.push_back(std::move(s));
  SetImu(states_.size() - 1, std::move(imu));
}

std::vector<double*> Window::ImuBlocks(size_t i) const {
  return {states_[i - 1]->pose, states_[i - 1]->motion, states_[i]->pose, states_[i]->motion};
}

void Window::SetImu(size_t i, std::unique_ptr<factors::ImuFactor> imu) {
  State& s = *states_[i];
  RemoveResidual(s.imu_block);
  s.imu = std::move(imu);
  s.imu_block = problem_->AddResidualBlock(s.imu.get(), nullptr, ImuBlocks(i));
}

void Window::SetPrior(std::unique_ptr<factors::PriorFactor> prior) {
  for (ceres::ResidualBlockId block : prior_blocks_) RemoveResidual(block);
  prior_blocks_.clear();
  prior_ = std::move(prior);
  prior_pieces_.clear();
  if (prior_ && prior_->num_residuals() > 0) {
    prior_pieces_ = prior_->Pieces();
    for (const auto& piece : prior_pieces_) {
      prior_blocks_.push_back(problem_->AddResidualBlock(piece.get(), nullptr, piece->Blocks()));
    }
  }
}

bool Window::InPrior(const Landmark& l) const {
  if (prior_blocks_.empty()) return false;
  for (const factors::Variable& v : prior_->variables()) {
    if (v.values == l.inverse_depth) return true;
  }
  return false;
}

void Window::AnchorAt(Landmark* l, int64_t anchor_id) {
  l->anchor_id = anchor_id;
  l->fixed_anchor = fixed_anchors_;
  if (fixed_anchors_) std::copy_n(FindState(anchor_id)->pose, kPoseAmbient, l->anchor_pose);
}

bool Window::InPrior(const State& s) const {
  if (prior_blocks_.empty()) return false;
  for (const factors::Variable& v : prior_->variables()) {
    if (v.values == s.pose || v.values == s.motion) return true;
  }
  return false;
}

void Window::RemoveSightingIn(Landmark* l, int64_t state_id) {
  for (size_t k = 0; k < l->sightings.size(); ++k) {
    if (l->sightings[k].state_id != state_id) continue;
    RemoveSighting(l, k);
    break;
  }
}

void Window::RemoveSighting(Landmark* l, size_t k) {
  RemoveResidual(l->sightings[k].block);
  l->sightings.erase(l->sightings.begin() + k);
}

void Window::Reanchor(int64_t track_id, int64_t anchor_id, const Vec3& inverse_depth) {
  Landmark* l = landmarks_.at(track_id).get();
  std::vector<Sighting> old = std::move(l->sightings);
  l->sightings.clear();
  for (const Sighting& s : old) RemoveResidual(s.block);
  l->anchor_id = anchor_id;
  Eigen::Map<Vec3>(l->inverse_depth) = inverse_depth;
  for (const Sighting& s : old) {
    AddSighting(l, s.state_id, FindState(s.state_id)->sightings.at(track_id));
  }
}

std::vector<factors::ImuStep> Window::DropNewest() {
  State& n = *states_.back();
  for (const auto& [track, uv] : n.sightings) {
    const auto it = landmarks_.find(track);
    if (it != landmarks_.end()) {
      Landmark& l = *it->second;
      if (l.anchor_id == n.id && !l.fixed_anchor) {
        RemoveLandmark(track);
        continue;
      }
      RemoveSightingIn(&l, n.id);
      if (l.sightings.size() < 2 && !InPrior(l)) RemoveLandmark(track);
    }
    const auto p = pending_.find(track);
    if (p != pending_.end() && !p->second.empty() && p->second.back().state_id == n.id) {
      p->second.pop_back();
      if (p->second.empty()) pending_.erase(p);
    }
  }
  std::vector<factors::ImuStep> steps;
  if (n.imu) steps = n.imu->preintegration().steps();
  RemoveResidual(n.imu_block);
  problem_->RemoveParameterBlock(n.pose);
  problem_->RemoveParameterBlock(n.motion);
  states_.pop_back();
  return steps;
}

std::vector<int64_t> Window::AnchoredIn(int64_t state_id) const {
  std::vector<int64_t> anchored;
  for (const auto& [track, l] : landmarks_) {
    if (l->anchor_id == state_id) anchored.push_back(track);
  }
  return anchored;
}

void Window::RemoveOldest(const std::vector<int64_t>* eliminated) {
  State& o = *states_.front();
  State& next = *states_[1];
  const std::vector<int64_t> removed = eliminated ? *eliminated : AnchoredIn(o.id);
  // With landmarks in the prior it may read the landmarks removed below, so it goes first;
  // otherwise after them (the order of removals is the order of Ceres' residual blocks, which
  // the default's bits depend on).
  if (eliminated) SetPrior(nullptr);
  // Sightings in o of landmarks that stay are dropped (marginalized with o when eliminated is
  // given; otherwise not made by this smoother, whose landmarks are anchored in o or later).
  for (const auto& [track, uv] : o.sightings) {
    const auto it = landmarks_.find(track);
    if (it == landmarks_.end() || (!eliminated && it->second->anchor_id == o.id)) continue;
    RemoveSightingIn(it->second.get(), o.id);
  }
  for (int64_t track : removed) RemoveLandmark(track);
  if (!eliminated) SetPrior(nullptr);
  RemoveResidual(next.imu_block);
  next.imu_block = nullptr;
  next.imu.reset();
  RemovePendingAndBlocks(o);
  states_.pop_front();
}

void Window::RemovePendingAndBlocks(const State& s) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    auto& v = it->second;
    v.erase(std::remove_if(v.begin(), v.end(),
                           [&](const PendingSighting& p) { return p.state_id == s.id; }),
            v.end());
    it = v.empty() ? pending_.erase(it) : std::next(it);
  }
  problem_->RemoveParameterBlock(s.pose);
  problem_->RemoveParameterBlock(s.motion);
}

void Window::RemoveState(size_t i, const std::vector<int64_t>& eliminated) {
  if (i == 0) {
    RemoveOldest(&eliminated);
    return;
  }
  State& n = *states_[i];
  State& next = *states_[i + 1];
  SetPrior(nullptr);
  for (const auto& [track, uv] : n.sightings) {
    const auto it = landmarks_.find(track);
    if (it != landmarks_.end()) RemoveSightingIn(it->second.get(), n.id);
  }
  for (int64_t track : eliminated) RemoveLandmark(track);
  RemoveResidual(n.imu_block);
  n.imu_block = nullptr;
  RemoveResidual(next.imu_block);
  next.imu_block = nullptr;
  next.imu.reset();
  RemovePendingAndBlocks(n);
  states_.erase(states_.begin() + static_cast<std::ptrdiff_t>(i));
}

void Window::AddSightings(const core::FeatureFrame& f) {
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

Sighting Window::MakeSighting(const Landmark& l, int64_t state_id, const Vec2& uv) {
  Sighting s;
  s.state_id = state_id;
  if (l.fixed_anchor) {
    s.cost = std::make_unique<factors::FixedAnchorReprojectionFactor>(
        uv, sensors_.assumed_sigma_px, &sensors_.camera, sensors_.g_bc, l.anchor_pose);
    s.blocks = {FindState(state_id)->pose, l.inverse_depth};
  } else if (state_id == l.anchor_id) {
    s.cost = std::make_unique<factors::AnchorReprojectionFactor>(uv, sensors_.assumed_sigma_px,
                                                                 &sensors_.camera);
    s.blocks = {l.inverse_depth};
  } else {
    s.cost = std::make_unique<factors::ReprojectionFactor>(uv, sensors_.assumed_sigma_px,
                                                           &sensors_.camera, sensors_.g_bc);
    s.blocks = {FindState(l.anchor_id)->pose, FindState(state_id)->pose, l.inverse_depth};
  }
  return s;
}

double Window::SquaredResidual(const Sighting& s, bool* ok) const {
  Vec2 r;
  *ok = s.cost->Evaluate(s.blocks.data(), r.data(), nullptr) && r.allFinite();
  return r.squaredNorm();
}

bool Window::AddSighting(Landmark* l, int64_t state_id, const Vec2& uv) {
  Sighting s = MakeSighting(*l, state_id, uv);
  bool ok = false;
  SquaredResidual(s, &ok);
  if (!ok) return false;
  s.block = problem_->AddResidualBlock(s.cost.get(), loss_, s.blocks);
  l->sightings.push_back(std::move(s));
  return true;
}

bool Window::AddLandmark(std::unique_ptr<Landmark> l) {
  if (free_slots_.empty()) return false;
  const double* values = l->inverse_depth;
  l->slot = free_slots_.back();
  free_slots_.pop_back();
  l->inverse_depth = landmark_values_.data() + 3 * static_cast<size_t>(l->slot);
  std::copy_n(values, 3, l->inverse_depth);
  problem_->AddParameterBlock(l->inverse_depth, 3);
  const int64_t track = l->track_id;
  for (const PendingSighting& p : pending_[track]) AddSighting(l.get(), p.state_id, p.uv);
  landmarks_.emplace(track, std::move(l));
  pending_.erase(track);
  return true;
}

void Window::RemoveLandmark(int64_t track_id) {
  const auto it = landmarks_.find(track_id);
  if (it == landmarks_.end()) return;
  for (Sighting& s : it->second->sightings) RemoveResidual(s.block);
  problem_->RemoveParameterBlock(it->second->inverse_depth);
  free_slots_.push_back(it->second->slot);
  landmarks_.erase(it);
}

void Window::AppendPrior(std::vector<FactorRef>* factors) const {
  if (!prior_blocks_.empty()) factors->push_back({prior_.get(), nullptr, prior_->Blocks()});
}

void Window::AppendImu(size_t i, std::vector<FactorRef>* factors) const {
  if (states_[i]->imu_block) factors->push_back({states_[i]->imu.get(), nullptr, ImuBlocks(i)});
}

FactorRef Window::SightingFactor(const Sighting& s) const {
  return {s.cost.get(), loss_, s.blocks};
}

std::vector<FactorRef> Window::AllFactors() const {
  std::vector<FactorRef> factors;
  for (const auto& piece : prior_pieces_)
    factors.push_back({piece.get(), nullptr, piece->Blocks()});
  for (size_t i = 1; i < states_.size(); ++i) AppendImu(i, &factors);
  for (const auto& [track, l] : landmarks_) {
    for (const Sighting& s : l->sightings) factors.push_back(SightingFactor(s));
  }
  return factors;
}

}  // namespace viomc::estimators::swf
