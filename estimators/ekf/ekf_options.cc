#include "estimators/ekf/ekf_options.h"

#include "core/validation.h"
#include "estimators/landmark_options.h"
#include "estimators/track_gate.h"

namespace viomc::estimators::ekf {

const core::OptionTable<EkfOptions>& EkfOptions::Table() {
  using core::InRange;
  using O = EkfOptions;
  static const core::OptionTable<EkfOptions> table = {
      {"max-features", &O::max_features, InRange(1, 500), "features in the state"},
      {"max-groups", &O::max_groups, InRange(1, 200), "reference poses in the state"},
      {"min-insert-batch", &O::min_insert_batch, core::CheckedAgainstAnotherField(),
       "insert features only when this many slots are free"},
      {"gate-probability", &O::gate_probability, InRange(1e-9, 1.0),
       "chi-square probability of the per-feature gate (1 disables it)"},
      GateFramesToEndTrackOption<O>(),
      {"extrinsics-prior-std", &O::extrinsics_prior_std, InRange(1e-12, 1.0),
       "std of the extrinsics in the state, rad and m"},
      {"min-parallax-deg", &O::min_parallax_deg, InRange(1e-6, 89.9),
       "parallax for two-view triangulation, deg"},
      {"init-log-depth-std", &O::init_log_depth_std, InRange(1e-6, 10.0),
       "log-depth std when a subfilter starts"},
      {"max-log-depth-std", &O::max_log_depth_std, InRange(1e-6, 10.0),
       "a candidate enters the state below this log-depth std"},
      {"min-subfilter-updates", &O::min_subfilter_updates, InRange(0, 1000),
       "and after this many subfilter updates"},
      {"insert-log-depth-std-scale", &O::insert_log_depth_std_scale, InRange(1.0, 100.0),
       "scale of the subfilter's log-depth std when a feature enters the state"},
      {"min-depth", &O::min_depth, core::Positive(), "m"},
      {"max-depth", &O::max_depth, core::CheckedAgainstAnotherField(), "m"},
      {"insertion",
       core::Enum(&O::insertion, {"joint", "subfilter"}),
       {},
       "how a feature enters the state:"},
      {"candidate-order",
       core::Enum(&O::candidate_order, {"oldest", "confident"}),
       {},
       "which qualified candidates enter first:"},
      {"clone-window", &O::clone_window, InRange(1, 100),
       "joint insertion: past frames whose body pose stays cloned in the state"},
      {"clone-stride", &O::clone_stride, InRange(1, 100), "frames between two clones"},
      {"subfilter-depth-transfer",
       &O::subfilter_depth_transfer,
       {},
       "subfilter insertion: carry the log-depth variance to the current view"},
      {"first-estimate-jacobians",
       &O::first_estimate_jacobians,
       {},
       "evaluate pose Jacobians at each pose's first estimate (FEJ): no information on yaw"},
  };
  return table;
}

bool EkfOptions::IsValid(std::string* why) const {
  return core::CheckOptions(Table(), *this, why) &&
         core::CheckRange("min-insert-batch", min_insert_batch, 1, max_features, why) &&
         CheckDepthRange(min_depth, max_depth, why);
}

}  // namespace viomc::estimators::ekf
