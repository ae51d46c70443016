#include "estimators/batch/batch_options.h"

#include "core/validation.h"

namespace viomc::estimators::batch {

const core::OptionTable<BatchOptions>& BatchOptions::Table() {
  using core::InRange;
  using core::Positive;
  using O = BatchOptions;
  static const core::OptionTable<BatchOptions> table = {
      {"causal",
       core::Enum(&O::causal, {"ekf", "swf"}),
       {},
       "the causal pass inside (Latest() and the starting values):"},
      {"min-track-views", &O::min_track_views, InRange(2, 100000),
       "sightings a track needs to become a point"},
      {"min-parallax-deg", &O::min_parallax_deg, InRange(1e-6, 89.9),
       "parallax for two-view triangulation of a point, deg"},
      {"min-depth", &O::min_depth, Positive(), "m"},
      {"max-depth", &O::max_depth, core::CheckedAgainstAnotherField(), "m"},
      {"loss",
       core::Enum(&O::loss, {"huber", "cauchy", "none"}),
       {},
       "robust loss of the pixel residuals:"},
      {"loss-scale", &O::loss_scale, InRange(1e-9, 1e6),
       "where the loss bends, in units of the assumed pixel sigma"},
      {"linear-solver",
       core::Enum(&O::linear_solver, {"sparse-normal-cholesky", "sparse-schur", "iterative-schur"}),
       {},
       ""},
      {"max-iterations", &O::max_iterations, InRange(1, 1000), "solver iterations"},
      {"function-tolerance", &O::function_tolerance, InRange(1e-16, 1.0),
       "stop when an iteration lowers the cost by less than this fraction"},
      {"covariance",
       &O::covariance,
       {},
       "per-frame covariances from the batch information (false: the causal pass's)"},
  };
  return table;
}

bool BatchOptions::IsValid(std::string* why) const {
  return core::CheckOptions(Table(), *this, why) &&
         core::CheckRange("max-depth", max_depth, min_depth * (1 + 1e-9), 1e9, why);
}

}  // namespace viomc::estimators::batch
