#include "estimators/batch/batch.h"

#include <ceres/ceres.h>

#include <chrono>
#include <limits>
#include <map>

#include "estimators/batch/trajectory_problem.h"
#include "estimators/factors/imu_preintegration.h"
#include "estimators/triangulation.h"

namespace viomc::estimators::batch {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::unique_ptr<ceres::LossFunction> MakeLoss(swf::Loss loss, double scale) {
  if (loss == swf::Loss::kHuber) return std::make_unique<ceres::HuberLoss>(scale);
  if (loss == swf::Loss::kCauchy) return std::make_unique<ceres::CauchyLoss>(scale);
  return nullptr;
}

}  // namespace

Batch::Batch(const SensorModel& sensors, const BatchOptions& options,
             std::unique_ptr<Estimator> causal)
    : sensors_(sensors), options_(options), causal_(std::move(causal)) {}

Batch::~Batch() = default;

void Batch::Initialize(const core::NavState& x0, const core::NavCovariance& P0) {
  causal_->Initialize(x0, P0);
  order_.Start(x0.t_ns);
  x0_ = x0;
  P0_ = P0;
  imu_.clear();
  frames_.clear();
  causal_estimates_.clear();
  smoothed_.reset();
  info_ = BatchSolveInfo();
}

void Batch::AddImu(const core::ImuSample& s) {
  order_.Imu(s.t_ns);
  causal_->AddImu(s);
  imu_.push_back(s);
  smoothed_.reset();
}

void Batch::AddFrame(const core::FeatureFrame& f) {
  if (!order_.Take(f.t_ns)) return;
  causal_->AddFrame(f);
  frames_.push_back(f);
  causal_estimates_.push_back(causal_->Latest());
  smoothed_.reset();
}

core::NavEstimate Batch::Latest() const { return causal_->Latest(); }

EstimatorStats Batch::Stats() const {
  EstimatorStats stats = causal_->Stats();
  stats.solver_iterations += info_.iterations;
  stats.update_time_s += info_.solve_time_s + info_.covariance_time_s;
  return stats;
}

std::optional<std::vector<core::NavEstimate>> Batch::Smoothed() {
  if (!smoothed_) Solve();
  return smoothed_;
}

void Batch::Solve() {
  info_ = BatchSolveInfo();
  smoothed_.emplace();
  if (frames_.empty()) return;
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options_.loss, options_.loss_scale);
  TrajectoryProblem problem(loss.get());
  // States: x0's time (with the prior), then every frame after it.
  std::vector<int> frame_state(frames_.size());
  problem.AddState(x0_, nullptr);
  problem.SetPrior(P0_);
  for (size_t i = 0; i < frames_.size(); ++i) {
    const core::NavState& x = causal_estimates_[i].x;
    if (frames_[i].t_ns == x0_.t_ns) {
      problem.mutable_states()[0].Set(x);
      frame_state[i] = 0;
      continue;
    }
    const core::NavState prev = problem.states().back().Nav();
    factors::ImuPreintegration preintegration(prev.b_g, prev.b_a, sensors_.imu);
    preintegration.Integrate(factors::StepsBetween(imu_, prev.t_ns, frames_[i].t_ns));
    problem.AddState(x, std::make_unique<factors::ImuFactor>(preintegration, sensors_.gravity_s));
    frame_state[i] = problem.States() - 1;
  }
  // Points: every track with enough sightings that triangulates from the causal poses.
  std::map<int64_t, std::vector<std::pair<int, core::Vec2>>> tracks;
  for (size_t i = 0; i < frames_.size(); ++i) {
    for (const core::FeatureObservation& o : frames_[i].features) {
      tracks[o.track_id].emplace_back(frame_state[i], o.uv);
    }
  }
  const TriangulationOptions triangulation = EstimatorTriangulationOptions(
      options_.min_parallax_deg, options_.min_depth, options_.max_depth, sensors_.assumed_sigma_px,
      sensors_.camera.fx);
  for (const auto& [track, sightings] : tracks) {
    if (static_cast<int>(sightings.size()) < options_.min_track_views) continue;
    std::vector<Observation> observations;
    for (const auto& [state, uv] : sightings) {
      const BatchState& s = problem.states()[state];
      observations.push_back({factors::GetPose(s.pose.data()) * sensors_.g_bc, uv});
    }
    const TrackTriangulation t = TriangulateTrack(observations, sensors_.camera, triangulation);
    bool ok = t.ok;
    core::Vec3 X_s = t.X_s;
    if (ok) {
      const RefinedPoint refined = RefineInverseDepth(observations, 0, t.X_s, sensors_.camera,
                                                      sensors_.assumed_sigma_px, 10);
      if (refined.converged) X_s = refined.X_s;
    }
    std::vector<std::unique_ptr<factors::PointReprojectionFactor>> costs;
    for (size_t k = 0; ok && k < sightings.size(); ++k) {
      costs.push_back(std::make_unique<factors::PointReprojectionFactor>(
          sightings[k].second, sensors_.assumed_sigma_px, &sensors_.camera, sensors_.g_bc));
      core::Vec2 r;
      ok =
          costs.back()->Linearize(observations[k].g_sc * sensors_.g_bc.Inverse(), X_s, &r, nullptr);
    }
    if (!ok) {
      ++info_.tracks_left_out;
      continue;
    }
    const int point = problem.AddPoint(X_s);
    for (size_t k = 0; k < sightings.size(); ++k) {
      problem.AddSighting(sightings[k].first, point, std::move(costs[k]));
    }
  }
  info_.states = problem.States();
  info_.points = problem.Points();
  info_.sightings = problem.Sightings();

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  problem.AddTo(&ceres_problem);
  ceres::Solver::Options o;
  switch (options_.linear_solver) {
    case BatchSolver::kSparseNormalCholesky:
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      break;
    case BatchSolver::kSparseSchur:
      o.linear_solver_type = ceres::SPARSE_SCHUR;
      break;
    case BatchSolver::kIterativeSchur:
      o.linear_solver_type = ceres::ITERATIVE_SCHUR;
      o.preconditioner_type = ceres::SCHUR_JACOBI;
      break;
  }
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.max_num_iterations = options_.max_iterations;
  o.function_tolerance = options_.function_tolerance;
  // As in the smoother (swf.cc): start almost as Gauss-Newton, since the common position and
  // yaw are held only by the prior and default damping would crawl along them.
  o.initial_trust_region_radius = 1e12;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  const auto start = Clock::now();
  ceres::Solve(o, &ceres_problem, &summary);
  info_.solve_time_s = Seconds(start);
  info_.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  info_.initial_cost = summary.initial_cost;
  info_.final_cost = summary.final_cost;

  std::vector<core::NavCovariance> covariances;
  if (options_.covariance) {
    const auto covariance_start = Clock::now();
    const MarginalsResult m = problem.Marginals({}, true);
    info_.covariance_time_s = Seconds(covariance_start);
    info_.max_front = m.max_front;
    info_.covariance_ok = m.ok;
    if (m.ok) covariances = m.smoothed;
  }
  smoothed_->reserve(frames_.size());
  for (size_t i = 0; i < frames_.size(); ++i) {
    core::NavEstimate e;
    e.x = problem.states()[frame_state[i]].Nav();
    e.x.t_ns = frames_[i].t_ns;
    if (!options_.covariance) {
      e.P = causal_estimates_[i].P;
    } else if (info_.covariance_ok) {
      e.P = covariances[frame_state[i]];
    } else {
      e.P.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    smoothed_->push_back(e);
  }
}

}  // namespace viomc::estimators::batch
