/// The sliding window of `swf` (swf.h): its states, landmarks, sightings and pending tracks, and
/// the Ceres problem that holds them as parameter and residual blocks.
///
/// The window only keeps the books: it adds and removes states, sightings and landmarks with
/// their blocks, in the order the smoother asks for, and lists the factors. What to add or remove
/// (keyframes, triangulation, the gate, marginalization) is the smoother's.
///
/// A sighting of a landmark in its anchor state is the pixel residual of the landmark alone
/// (AnchorReprojectionFactor); in any other state it also reads the anchor's and the observing
/// state's poses (ReprojectionFactor). Window::MakeSighting makes that choice, once for every use.
#pragma once

#include <ceres/ceres.h>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>
#include <vector>

#include "core/types.h"
#include "estimators/estimator.h"
#include "estimators/factors/imu_factor.h"
#include "estimators/factors/imu_preintegration.h"
#include "estimators/factors/normal_equations.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/prior_factor.h"

namespace viomc::estimators::swf {

/// One window state.
struct State {
  int64_t id = 0;
  int64_t t_ns = 0;
  double pose[factors::kPoseAmbient] = {0, 0, 0, 1, 0, 0, 0};
  double motion[factors::kMotionSize] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  bool has_frame = false;
  bool keyframe = true;
  std::unique_ptr<factors::ImuFactor> imu;  ///< from the previous state to this one
  ceres::ResidualBlockId imu_block = nullptr;
  std::unordered_map<int64_t, core::Vec2> sightings;  ///< every track of its frame

  core::NavState Nav() const;
  void Set(const core::NavState& x);
  /// The pose and motion blocks as variables of normal equations.
  factors::Variable PoseVariable() { return {pose, factors::kPoseAmbient, true}; }
  factors::Variable MotionVariable() { return {motion, factors::kMotionSize, false}; }
};

/// A pixel residual of a landmark.
struct Sighting {
  int64_t state_id = 0;
  std::unique_ptr<ceres::CostFunction> cost;
  std::vector<double*> blocks;  ///< the parameter blocks `cost` reads, in its order
  ceres::ResidualBlockId block = nullptr;
};

/// An inverse-depth landmark anchored in the camera of state anchor_id, or, with fixed anchors
/// (Window::set_fixed_anchors), in the camera of the constant pose anchor_pose: a copy of that
/// state's pose when the landmark was made, kept for its life.
struct Landmark {
  int64_t track_id = 0;
  int64_t anchor_id = 0;
  bool fixed_anchor = false;
  double anchor_pose[factors::kPoseAmbient] = {0, 0, 0, 1, 0, 0, 0};
  double* inverse_depth = nullptr;  ///< (alpha, beta, rho): its slot of Window's landmark values
  int slot = -1;
  std::vector<Sighting> sightings;
  int rejected_frames = 0;  ///< consecutive frames in which the gate rejected a sighting of it

  factors::Variable Variable() const { return {inverse_depth, 3, false}; }
};

/// A sighting of a track that has no landmark yet.
struct PendingSighting {
  int64_t state_id = 0;
  core::Vec2 uv = core::Vec2::Zero();
};

/// The window's books and its Ceres problem (file comment).
class Window {
 public:
  /// sensors: the pixel residuals' camera, extrinsics and sigma; loss: theirs (nullptr: plain
  /// least squares); both not owned and outliving the window. Room for `slots` landmarks.
  Window(const SensorModel& sensors, ceres::LossFunction* loss, int slots);

  /// Landmarks made from now on are anchored in a constant copy of their anchor state's pose
  /// (every sighting a FixedAnchorReprojectionFactor), so they may outlive that state.
  void set_fixed_anchors(bool on) { fixed_anchors_ = on; }
  /// Sets l's anchor state (and, with fixed anchors, copies its pose into l->anchor_pose).
  void AnchorAt(Landmark* l, int64_t anchor_id);

  /// Empties the window into a new problem that holds one state with the values x0 (no prior).
  void Reset(const core::NavState& x0);

  ceres::Problem& problem() { return *problem_; }
  const SensorModel& sensors() const { return sensors_; }
  const std::deque<std::unique_ptr<State>>& states() const { return states_; }
  const std::map<int64_t, std::unique_ptr<Landmark>>& landmarks() const { return landmarks_; }
  const std::map<int64_t, std::vector<PendingSighting>>& pending() const { return pending_; }
  /// The state with this id, nullptr if none.
  State* FindState(int64_t id);

  /// Appends a state at t_ns with the values x and the IMU factor from the newest state to it.
  void AddState(int64_t t_ns, const core::NavState& x, std::unique_ptr<factors::ImuFactor> imu);
  /// Replaces the IMU factor from state i - 1 to state i (i >= 1).
  void SetImu(size_t i, std::unique_ptr<factors::ImuFactor> imu);
  /// Removes the newest state with its sightings, the landmarks anchored in it or left with
  /// fewer than two sightings, and its pending sightings; returns its IMU interval's steps.
  std::vector<factors::ImuStep> DropNewest();
  /// Removes the oldest state: its sightings, the landmarks anchored in it, the prior, the IMU
  /// factor out of it, its pending sightings and its blocks. With `eliminated` (landmarks in the
  /// prior, swf.h): the landmarks removed are exactly those tracks, and every other landmark
  /// stays (it only loses its sighting in the oldest state).
  void RemoveOldest(const std::vector<int64_t>* eliminated = nullptr);
  /// Removes state i after MarginalizeStateKeepingLandmarks (landmarks in the prior): the prior,
  /// its sightings, the landmarks of `eliminated`, the IMU factors into and out of it, its
  /// pending sightings and its blocks; every other landmark stays. For i = 0 RemoveOldest;
  /// otherwise i must have a successor, which is then left without an IMU factor.
  void RemoveState(size_t i, const std::vector<int64_t>& eliminated);
  /// The tracks of the landmarks anchored in state `state_id`.
  std::vector<int64_t> AnchoredIn(int64_t state_id) const;

  /// Replaces the prior (nullptr or no residuals: none).
  void SetPrior(std::unique_ptr<factors::PriorFactor> prior);
  /// True when the prior constrains a block of s.
  bool InPrior(const State& s) const;
  /// True when the prior constrains landmark l (a variable of the prior: never removed while so).
  bool InPrior(const Landmark& l) const;
  const factors::PriorFactor* prior() const {
    return prior_blocks_.empty() ? nullptr : prior_.get();
  }

  /// Records the frame's tracks in the newest state: a sighting for each landmark (unless its
  /// track was ended), a pending sighting otherwise; pending tracks the frame lacks are dropped.
  void AddSightings(const core::FeatureFrame& f);
  /// The residual of landmark l seen at uv in state `state_id` (file comment), not yet added to
  /// the problem.
  Sighting MakeSighting(const Landmark& l, int64_t state_id, const core::Vec2& uv);
  /// |r|^2 of a sighting at the current values; *ok is false when it cannot be evaluated.
  double SquaredResidual(const Sighting& s, bool* ok) const;
  /// Adds a sighting of l to the problem; false (nothing added) when it cannot be evaluated.
  bool AddSighting(Landmark* l, int64_t state_id, const core::Vec2& uv);
  /// Removes the k-th sighting of l.
  void RemoveSighting(Landmark* l, size_t k);
  /// Removes l's sighting in state `state_id`, if any.
  void RemoveSightingIn(Landmark* l, int64_t state_id);
  /// Moves landmark `track_id` to the camera of state `anchor_id` with the values
  /// inverse_depth (the same point, re-expressed by the caller) and rebuilds the residuals of
  /// its sightings for the new anchor (MakeSighting); a sighting that can no longer be
  /// evaluated is dropped.
  void Reanchor(int64_t track_id, int64_t anchor_id, const core::Vec3& inverse_depth);
  /// Adds landmark l (its anchor, track and values set; inverse_depth pointing to the values)
  /// into a free slot with a sighting for each pending one of its track, which then stops being
  /// pending. False (nothing added) when every slot is taken.
  bool AddLandmark(std::unique_ptr<Landmark> l);
  /// Removes a landmark and its sightings (nothing if there is none).
  void RemoveLandmark(int64_t track_id);
  /// The track gets no more sightings.
  void EndTrack(int64_t track_id) { ended_.insert(track_id); }
  /// True when the track is seen in the newest state and was not ended by EndTrack.
  bool Tracked(int64_t track_id) const {
    return states_.back()->sightings.count(track_id) && !ended_.count(track_id);
  }

  /// Appends the prior, if any.
  void AppendPrior(std::vector<factors::FactorRef>* factors) const;
  /// Appends the IMU factor into state i, if any.
  void AppendImu(size_t i, std::vector<factors::FactorRef>* factors) const;
  /// A sighting's residual block.
  factors::FactorRef SightingFactor(const Sighting& s) const;
  /// Every residual block of the window: the prior (its pieces), the IMU factors, the sightings.
  std::vector<factors::FactorRef> AllFactors() const;

 private:
  void RemoveResidual(ceres::ResidualBlockId block) {
    if (block) problem_->RemoveResidualBlock(block);
  }
  /// The IMU factor's blocks into state i: pose and motion of i - 1, then of i.
  std::vector<double*> ImuBlocks(size_t i) const;
  /// Drops the pending sightings made in state s and removes its pose and motion blocks (the
  /// last step of removing a state; s itself is erased by the caller).
  void RemovePendingAndBlocks(const State& s);

  const SensorModel& sensors_;
  ceres::LossFunction* loss_;
  factors::PoseManifold manifold_;
  std::unique_ptr<ceres::Problem> problem_;
  std::deque<std::unique_ptr<State>> states_;
  std::map<int64_t, std::unique_ptr<Landmark>> landmarks_;
  std::map<int64_t, std::vector<PendingSighting>> pending_;
  std::set<int64_t> ended_;  ///< tracks ended by the gate
  std::unique_ptr<factors::PriorFactor> prior_;
  /// The prior in the problem: its pieces (PriorFactor::Pieces), one residual block each.
  std::vector<std::unique_ptr<factors::PriorFactor>> prior_pieces_;
  std::vector<ceres::ResidualBlockId> prior_blocks_;
  int64_t next_state_id_ = 0;
  bool fixed_anchors_ = false;
  /// The landmarks' parameter blocks: slot k is landmark_values_[3k, 3k + 3), `slots`
  /// slots in one array allocated once. Their address order is thus their slot order, which
  /// depends only on the trial (free slots are reused last-freed first), so the solver's
  /// ordering (Swf's Solve) is the same on any thread and heap.
  std::vector<double> landmark_values_;
  std::vector<int> free_slots_;  ///< back() is the next slot to use
};

}  // namespace viomc::estimators::swf
