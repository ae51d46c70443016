#include "estimators/batch/batch_options.h"

#include "estimators/landmark_options.h"

namespace viomc::estimators::batch {

const core::OptionTable<BatchOptions>& BatchOptions::Table() {
  using core::InRange;
  using O = BatchOptions;
  static const core::OptionTable<BatchOptions> table = [] {
    core::OptionTable<BatchOptions> rows = {
        {"causal",
         core::Enum(&O::causal, {"ekf", "swf"}),
         {},
         "the causal pass inside (Latest() and the starting values):"},
        {"min-track-views", &O::min_track_views, InRange(2, 100000),
         "sightings a track needs to become a point"},
    };
    AppendLandmarkOptions(&rows);
    const core::OptionTable<BatchOptions> rest = {
        {"linear-solver",
         core::Enum(&O::linear_solver,
                    {"sparse-normal-cholesky", "sparse-schur", "iterative-schur"}),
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
    rows.insert(rows.end(), rest.begin(), rest.end());
    return rows;
  }();
  return table;
}

bool BatchOptions::IsValid(std::string* why) const {
  return core::CheckOptions(Table(), *this, why) && CheckDepthRange(min_depth, max_depth, why);
}

}  // namespace viomc::estimators::batch
