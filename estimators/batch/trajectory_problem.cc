#include "estimators/batch/trajectory_problem.h"

#include "estimators/factors/normal_equations.h"
#include "estimators/factors/schur_complement.h"

namespace viomc::estimators::batch {

using factors::kMotionSize;
using factors::kPoseAmbient;
using factors::kPoseTangent;

core::NavState BatchState::Nav() const {
  core::NavState x;
  x.t_ns = t_ns;
  const core::Pose g = factors::GetPose(pose.data());
  x.R_sb = g.R;
  x.T_sb = g.T;
  x.V_sb = Eigen::Map<const core::Vec3>(motion.data());
  x.b_g = Eigen::Map<const core::Vec3>(motion.data() + 3);
  x.b_a = Eigen::Map<const core::Vec3>(motion.data() + 6);
  return x;
}

void BatchState::Set(const core::NavState& x) {
  t_ns = x.t_ns;
  factors::SetPose(x.R_sb, x.T_sb, pose.data());
  Eigen::Map<core::Vec3>(motion.data()) = x.V_sb;
  Eigen::Map<core::Vec3>(motion.data() + 3) = x.b_g;
  Eigen::Map<core::Vec3>(motion.data() + 6) = x.b_a;
}

void TrajectoryProblem::AddState(const core::NavState& x, std::unique_ptr<factors::ImuFactor> imu) {
  states_.emplace_back();
  states_.back().Set(x);
  states_.back().imu = std::move(imu);
  by_state_.emplace_back();
}

void TrajectoryProblem::SetPrior(const core::NavCovariance& P0) {
  BatchState& s = states_.front();
  factors::NormalEquations eq;
  eq.variables = {{s.pose.data(), kPoseAmbient, true}, {s.motion.data(), kMotionSize, false}};
  eq.offsets = {0, kPoseTangent};
  eq.H = factors::ScaledPseudoInverse(0.5 * (P0 + P0.transpose()));
  eq.b = Eigen::VectorXd::Zero(core::kNavDim);
  prior_ = factors::PriorFactor::FromNormalEquations(eq);
}

int TrajectoryProblem::AddPoint(const core::Vec3& X_s) {
  points_.push_back(X_s);
  spans_.emplace_back(-1, -1);
  return Points() - 1;
}

void TrajectoryProblem::AddSighting(int state, int point,
                                    std::unique_ptr<factors::PointReprojectionFactor> cost) {
  auto& span = spans_[point];
  if (span.first < 0) span.first = state;
  span.second = state;
  by_state_[state].push_back({state, point, std::move(cost)});
  ++sightings_count_;
}

void TrajectoryProblem::AddTo(ceres::Problem* problem) {
  for (BatchState& s : states_) {
    problem->AddParameterBlock(s.pose.data(), kPoseAmbient, &manifold_);
    problem->AddParameterBlock(s.motion.data(), kMotionSize);
  }
  for (core::Vec3& X : points_) problem->AddParameterBlock(X.data(), 3);
  if (prior_) {
    problem->AddResidualBlock(prior_.get(), nullptr, prior_->Blocks());
  }
  for (size_t k = 1; k < states_.size(); ++k) {
    BatchState &a = states_[k - 1], &b = states_[k];
    problem->AddResidualBlock(b.imu.get(), nullptr, a.pose.data(), a.motion.data(), b.pose.data(),
                              b.motion.data());
  }
  for (auto& sightings : by_state_) {
    for (BatchSighting& s : sightings) {
      problem->AddResidualBlock(s.cost.get(), const_cast<ceres::LossFunction*>(loss_),
                                states_[s.state].pose.data(), points_[s.point].data());
    }
  }
}

bool StatesInformation(const ceres::CostFunction& cost, const std::vector<double*>& blocks,
                       Eigen::MatrixXd* information) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int rows = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<RowMajor> ambient;
  std::vector<double*> pointers;
  for (int32_t size : sizes) {
    ambient.emplace_back(rows, size);
    pointers.push_back(ambient.back().data());
  }
  Eigen::VectorXd r(rows);
  if (!cost.Evaluate(blocks.data(), r.data(), pointers.data())) return false;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, kStateDim * (blocks.size() / 2));
  int col = 0;
  factors::PoseManifold manifold;
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (sizes[b] == kPoseAmbient) {
      Eigen::Matrix<double, kPoseAmbient, kPoseTangent, Eigen::RowMajor> plus;
      manifold.PlusJacobian(blocks[b], plus.data());
      J.middleCols(col, kPoseTangent) = ambient[b] * plus;
      col += kPoseTangent;
    } else {
      J.middleCols(col, sizes[b]) = ambient[b];
      col += sizes[b];
    }
  }
  *information = J.transpose() * J;
  return information->allFinite();
}

bool TrajectoryProblem::Terms(int k, FrameTerms* terms) const {
  const BatchState& s = states_[k];
  terms->points.clear();
  if (k == 0) {
    terms->first_state = 0;
    terms->states_information = Eigen::MatrixXd::Zero(kStateDim, kStateDim);
    if (prior_) {
      std::vector<double*> blocks = prior_->Blocks();
      if (!StatesInformation(*prior_, blocks, &terms->states_information)) return false;
    }
  } else {
    const BatchState& a = states_[k - 1];
    terms->first_state = k - 1;
    const std::vector<double*> blocks = {
        const_cast<double*>(a.pose.data()), const_cast<double*>(a.motion.data()),
        const_cast<double*>(s.pose.data()), const_cast<double*>(s.motion.data())};
    if (!StatesInformation(*s.imu, blocks, &terms->states_information)) return false;
  }
  const core::Pose g = factors::GetPose(s.pose.data());
  for (const BatchSighting& sighting : by_state_[k]) {
    PointTerm t;
    t.point = sighting.point;
    factors::PointSightingJacobian J;
    core::Vec2 r;
    if (!sighting.cost->Linearize(g, points_[sighting.point], &r, &J)) return false;
    t.d_r_d_pose = J.d_r_d_pose;
    t.d_r_d_point = J.d_r_d_point;
    if (loss_) {
      double rho[3];
      loss_->Evaluate(r.squaredNorm(), rho);
      t.weight = rho[1];
    }
    terms->points.push_back(t);
  }
  return true;
}

MarginalsResult TrajectoryProblem::Marginals(const std::vector<int>& filter_frames,
                                             bool smooth) const {
  bool ok = true;
  MarginalsResult result = batch::Marginals(
      States(), spans_, [&](int k, FrameTerms* t) { ok = Terms(k, t) && ok; }, filter_frames,
      smooth);
  result.ok = result.ok && ok;
  return result;
}

}  // namespace viomc::estimators::batch
