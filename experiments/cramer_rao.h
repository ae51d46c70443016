/// The Cramer-Rao lower bound of a setting (docs/batch.md): the inverse Fisher information of the
/// trial's measurement models at the ground truth, per frame.
///
/// Model (noise settings: white pixel noise only; drift and misattribution are not in it):
/// the full-batch problem of estimators/batch/trajectory_problem.h with
///   states   the true pose and velocity of every frame, biases at their mean (zero),
///   points   the true point of every track with >= 2 sightings,
///   IMU      the noise-free samples (true body rate and specific force), preintegrated about
///            the true biases with the trial's true noise densities,
///   pixels   the perfect pixels with the true sigma_p,
///   prior    P0 on the first state.
/// With Gaussian models the Fisher information is J^T J of the whitened residuals (eq.
/// batch_information) at the truth (where every residual is zero), so
///   smoothing bound at frame k = Cov(x_k) block of J^-1 over all terms,
///   filtering bound at frame k = that of the terms of frames <= k,
/// both by time_ordered_marginals.h. With the prior on x_0 and the IMU's process noise this is the
/// posterior (Bayesian) bound for the one true trajectory of the world, evaluated at it rather
/// than averaged over trajectories.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "estimators/batch/trajectory_problem.h"
#include "simulation/scenario.h"

namespace viomc::experiments {

/// How the bound is computed.
struct BoundOptions {
  double filter_interval_s = 0.5;  ///< the filtering bound on frames this far apart, s, > 0
};

/// The bound of one setting.
struct CramerRaoBound {
  bool ok = false;
  std::string why;                             ///< when not ok
  std::vector<int64_t> frame_t_ns;             ///< every frame
  std::vector<core::NavCovariance> smoothing;  ///< at frame_t_ns
  std::vector<int64_t> filter_t_ns;            ///< the frames of the time grid
  std::vector<core::NavCovariance> filtering;  ///< at filter_t_ns
  int points = 0;
  int sightings = 0;
  int max_front = 0;  ///< largest live dimension of the elimination
};

/// The problem at the truth (file comment); its pixel residuals have sigma trial.sigma_px, which
/// must be > 0.
std::unique_ptr<estimators::batch::TrajectoryProblem> ProblemAtTruth(
    const simulation::World& world, const simulation::TrialOptions& trial,
    const core::NavCovariance& P0);

/// The bound (file comment); not ok when sigma_p is 0 (no finite bound) or the information is
/// not positive definite.
CramerRaoBound ComputeCramerRaoBound(const simulation::World& world,
                                     const simulation::TrialOptions& trial,
                                     const core::NavCovariance& P0, const BoundOptions& options);

/// bound.csv of `viomc bound` and the sweep's bound/SETTING.csv: one line per frame of each bound,
/// `t_s,kind,std_rot_x_rad,std_rot_y_rad,std_rot_z_rad,std_pos_x_m,std_pos_y_m,std_pos_z_m,
/// trace_rot_rad2,trace_pos_m2`, kind `smoothing` (every frame) then `filtering` (the grid).
std::string FormatBoundCsv(const CramerRaoBound& bound);

/// sqrt of the mean over P of the trace of their 3x3 block at `offset` (core::kPos: the RMS
/// position bound, m; core::kRot: rotation, rad); NaN for none.
double RmsOfTrace(const std::vector<core::NavCovariance>& P, int offset);

}  // namespace viomc::experiments
