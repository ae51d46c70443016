#include "experiments/cramer_rao.h"

#include <cmath>
#include <map>

#include "core/text_io.h"
#include "core/time.h"
#include "estimators/factors/imu_preintegration.h"

namespace viomc::experiments {

using estimators::batch::TrajectoryProblem;
namespace factors = estimators::factors;

std::unique_ptr<TrajectoryProblem> ProblemAtTruth(const simulation::World& world,
                                                  const simulation::TrialOptions& trial,
                                                  const core::NavCovariance& P0) {
  auto problem = std::make_unique<TrajectoryProblem>(nullptr);
  std::vector<core::ImuSample> samples;
  for (size_t k = 0; k + 1 < world.trajectory.size(); ++k) {
    const simulation::TrajectorySample& s = world.trajectory[k];
    samples.push_back({s.t_ns, s.gyro_b, s.accel_b});
  }
  auto truth = [&](int64_t tick) {
    const simulation::TrajectorySample& s = world.trajectory[tick];
    core::NavState x;
    x.t_ns = s.t_ns;
    x.R_sb = s.R_sb;
    x.T_sb = s.T_sb;
    x.V_sb = s.V_sb;
    return x;
  };
  const double sigma = trial.corruption.sigma_px;
  std::map<int64_t, std::vector<std::pair<int, const simulation::PerfectObservation*>>> tracks;
  for (size_t i = 0; i < world.frames.size(); ++i) {
    const simulation::PerfectFrame& f = world.frames[i];
    const core::NavState x = truth(f.tick);
    if (i == 0) {
      problem->AddState(x, nullptr);
      problem->SetPrior(P0);
    } else {
      factors::ImuPreintegration preintegration(x.b_g, x.b_a, trial.imu);
      preintegration.Integrate(factors::StepsBetween(samples, world.frames[i - 1].t_ns, f.t_ns));
      problem->AddState(
          x, std::make_unique<factors::ImuFactor>(preintegration, world.options.gravity_s()));
    }
    for (const simulation::PerfectObservation& o : f.observations) {
      tracks[o.track_id].emplace_back(static_cast<int>(i), &o);
    }
  }
  for (const auto& [track, sightings] : tracks) {
    if (sightings.size() < 2) continue;
    const int point = problem->AddPoint(world.points[sightings.front().second->point_id]);
    for (const auto& [state, o] : sightings) {
      problem->AddSighting(state, point,
                           std::make_unique<factors::PointReprojectionFactor>(
                               o->uv, sigma, &world.options.camera, world.options.g_bc));
    }
  }
  return problem;
}

CramerRaoBound ComputeCramerRaoBound(const simulation::World& world,
                                     const simulation::TrialOptions& trial,
                                     const core::NavCovariance& P0, const BoundOptions& options) {
  CramerRaoBound bound;
  if (!(trial.corruption.sigma_px > 0.0)) {
    bound.why = "sigma_p = 0: exact pixels have no finite bound";
    return bound;
  }
  if (world.frames.empty()) {
    bound.why = "no frames";
    return bound;
  }
  const std::unique_ptr<TrajectoryProblem> problem = ProblemAtTruth(world, trial, P0);
  std::vector<int> grid;
  const int64_t step_ns = std::llround(options.filter_interval_s * 1e9);
  int64_t next_ns = world.frames.front().t_ns;
  for (size_t i = 0; i < world.frames.size(); ++i) {
    if (world.frames[i].t_ns < next_ns && i + 1 < world.frames.size()) continue;
    grid.push_back(static_cast<int>(i));
    bound.filter_t_ns.push_back(world.frames[i].t_ns);
    next_ns = world.frames[i].t_ns + step_ns;
  }
  const estimators::batch::MarginalsResult m = problem->Marginals(grid, true);
  bound.points = problem->Points();
  bound.sightings = problem->Sightings();
  bound.max_front = m.max_front;
  if (!m.ok) {
    bound.why = "the information at the truth is not positive definite";
    bound.filter_t_ns.clear();
    return bound;
  }
  bound.ok = true;
  for (const simulation::PerfectFrame& f : world.frames) bound.frame_t_ns.push_back(f.t_ns);
  bound.smoothing = m.smoothed;
  bound.filtering = m.filtered;
  return bound;
}

namespace {

/// One bound.csv row: time, kind, the pose's standard deviations and traces.
void AppendRow(int64_t t_ns, const char* kind, const core::NavCovariance& P, std::string* out) {
  core::AppendNumber(out, core::ToSeconds(t_ns));
  *out += ',';
  *out += kind;
  for (int i = 0; i < 6; ++i) {
    *out += ',';
    core::AppendNumber(out, std::sqrt(P(i, i)));
  }
  for (double trace : {P.block<3, 3>(core::kRot, core::kRot).trace(),
                       P.block<3, 3>(core::kPos, core::kPos).trace()}) {
    *out += ',';
    core::AppendNumber(out, trace);
  }
  *out += '\n';
}

}  // namespace

std::string FormatBoundCsv(const CramerRaoBound& bound) {
  std::string csv =
      "t_s,kind,std_rot_x_rad,std_rot_y_rad,std_rot_z_rad,std_pos_x_m,std_pos_y_m,std_pos_z_m,"
      "trace_rot_rad2,trace_pos_m2\n";
  for (size_t i = 0; i < bound.smoothing.size(); ++i) {
    AppendRow(bound.frame_t_ns[i], "smoothing", bound.smoothing[i], &csv);
  }
  for (size_t i = 0; i < bound.filtering.size(); ++i) {
    AppendRow(bound.filter_t_ns[i], "filtering", bound.filtering[i], &csv);
  }
  return csv;
}

double RmsOfTrace(const std::vector<core::NavCovariance>& P, int offset) {
  double sum = 0.0;
  for (const core::NavCovariance& p : P) sum += p.block<3, 3>(offset, offset).trace();
  return P.empty() ? std::nan("") : std::sqrt(sum / P.size());
}

}  // namespace viomc::experiments
