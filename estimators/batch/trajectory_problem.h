/// The full-batch problem of a trajectory (docs/batch.md): one state per frame, one point per
/// track, the start prior, IMU factors between consecutive states, a pixel residual per sighting.
/// The `batch` smoother solves it at its causal estimates; the Cramer-Rao bound
/// (experiments/cramer_rao.h) builds it at the ground truth and only linearizes it.
///
/// Factors (estimators/factors/): the prior r = J (x_0 [-] x0_prior) with J^T J = P0^-1
/// (prior_factor.h), ImuFactor from state k - 1 to k (imu_factor.h), PointReprojectionFactor
/// per sighting (point_reprojection_factor.h) under an optional robust loss. Information of a
/// state factor: J^T J with J its tangent Jacobian (ambient Jacobian times the pose manifold's
/// PlusJacobian); of a sighting: rho'(|r|^2) J^T J (the loss as a weight, as
/// normal_equations.h).
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <deque>
#include <memory>
#include <vector>

#include "core/camera.h"
#include "core/types.h"
#include "estimators/batch/time_ordered_marginals.h"
#include "estimators/factors/imu_factor.h"
#include "estimators/factors/point_reprojection_factor.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/prior_factor.h"

namespace viomc::estimators::batch {

/// One state of the problem.
struct BatchState {
  int64_t t_ns = 0;
  std::array<double, factors::kPoseAmbient> pose = {0, 0, 0, 1, 0, 0, 0};
  std::array<double, factors::kMotionSize> motion = {};
  std::unique_ptr<factors::ImuFactor> imu;  ///< from the previous state; none for state 0

  core::NavState Nav() const;
  void Set(const core::NavState& x);
};

/// One pixel residual.
struct BatchSighting {
  int state = 0;
  int point = 0;
  std::unique_ptr<factors::PointReprojectionFactor> cost;
};

/// The problem's variables and factors (file comment).
class TrajectoryProblem {
 public:
  /// States first (AddState), then points and sightings. loss: of the pixel residuals, not
  /// owned (nullptr: none).
  explicit TrajectoryProblem(const ceres::LossFunction* loss) : loss_(loss) {}

  /// Appends a state at x.t_ns with values x; imu: the factor from the previous state (nullptr
  /// for the first).
  void AddState(const core::NavState& x, std::unique_ptr<factors::ImuFactor> imu);
  /// The start prior on state 0: mean x0 (the state's values when called), covariance P0.
  void SetPrior(const core::NavCovariance& P0);
  /// Appends a point at X_s; returns its index.
  int AddPoint(const core::Vec3& X_s);
  /// A sighting of `point` in `state`; sightings of a point come in increasing state order.
  void AddSighting(int state, int point, std::unique_ptr<factors::PointReprojectionFactor> cost);

  int States() const { return static_cast<int>(states_.size()); }
  int Points() const { return static_cast<int>(points_.size()); }
  int Sightings() const { return sightings_count_; }
  const std::deque<BatchState>& states() const { return states_; }
  std::deque<BatchState>& mutable_states() { return states_; }
  const core::Vec3& point(int j) const { return points_[j]; }
  double* mutable_point(int j) { return points_[j].data(); }
  /// The first and last state that see point j.
  const std::pair<int, int>& span(int j) const { return spans_[j]; }

  /// Puts every block and factor into `problem` (which must outlive nothing of this).
  void AddTo(ceres::Problem* problem);
  /// Frame k's information terms at the current values (time_ordered_marginals.h); false when
  /// a factor cannot be evaluated.
  bool Terms(int k, FrameTerms* terms) const;
  /// The marginals at the current values (time_ordered_marginals.h).
  MarginalsResult Marginals(const std::vector<int>& filter_frames, bool smooth) const;

 private:
  const ceres::LossFunction* loss_;
  factors::PoseManifold manifold_;
  std::deque<BatchState> states_;  ///< a deque: the prior and Ceres keep pointers into it
  std::unique_ptr<factors::PriorFactor> prior_;
  std::vector<core::Vec3> points_;
  std::vector<std::pair<int, int>> spans_;            ///< each point's first and last state
  std::vector<std::vector<BatchSighting>> by_state_;  ///< sightings of each state
  int sightings_count_ = 0;
};

/// J^T J of a cost over consecutive states' (pose, motion) blocks (pose tangent via
/// PlusJacobian), at the blocks' values; false when it cannot be evaluated.
bool StatesInformation(const ceres::CostFunction& cost, const std::vector<double*>& blocks,
                       Eigen::MatrixXd* information);

}  // namespace viomc::estimators::batch
