/// Options of the full-batch smoother (docs/batch.md).
#pragma once

#include <string>

#include "core/option_table.h"
#include "estimators/swf/swf_options.h"

namespace viomc::estimators::batch {

/// The causal pass that gives Latest() and the batch's starting values.
enum class Causal { kEkf, kSwf };

/// Ceres' linear solver of the batch solve.
enum class BatchSolver { kSparseNormalCholesky, kSparseSchur, kIterativeSchur };

/// Options of `batch`; reachable as --batch.NAME and in the INI section [batch]. The causal
/// pass reads its own estimator's options (--ekf.*, --swf.*).
struct BatchOptions {
  Causal causal = Causal::kEkf;        ///< the estimator run causally inside
  int min_track_views = 2;             ///< sightings a track needs to become a point, [2, 100000]
  double min_parallax_deg = 0.5;       ///< two-view triangulation parallax of a point, deg, (0, 90)
  double min_depth = 0.1;              ///< nearest accepted point depth, m, > 0
  double max_depth = 100.0;            ///< farthest accepted point depth, m, > min_depth
  swf::Loss loss = swf::Loss::kHuber;  ///< robust loss of the pixel residuals
  double loss_scale = 2.0;  ///< where the loss bends, in units of assumed_sigma_px, (0, 1e6]
  BatchSolver linear_solver = BatchSolver::kSparseNormalCholesky;  ///< Ceres' linear solver
  int max_iterations = 30;  ///< Levenberg-Marquardt iterations, [1, 1000]
  /// Relative cost decrease that stops it, [1e-16, 1]. From the causal start the cost settles
  /// in 3 iterations on the default 80 s trial (then changes by < 3e-7 of itself); 1e-9 took 8.
  double function_tolerance = 1e-6;
  bool covariance = true;  ///< per-frame covariances from the batch information (else the
                           ///< causal pass's)

  /// Every option's name, field, range and help (batch_options.cc).
  static const core::OptionTable<BatchOptions>& Table();
  /// True when every field is in range; otherwise says why (the message starts with the option).
  bool IsValid(std::string* why) const;
};

}  // namespace viomc::estimators::batch
