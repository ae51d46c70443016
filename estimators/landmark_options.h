/// The options every landmark-based back-end shares, declared once: the two-view parallax and
/// the depth range of its triangulation, and the robust loss of its pixel residuals. An options
/// struct that has the fields min_parallax_deg, min_depth, max_depth, loss (swf::Loss) and
/// loss_scale puts these rows in its table with AppendLandmarkOptions and checks the depth range
/// in its IsValid with CheckDepthRange.
#pragma once

#include <string>

#include "core/option_table.h"
#include "core/validation.h"
#include "estimators/swf/swf_options.h"

namespace viomc::estimators {

/// Appends min-parallax-deg, min-depth, max-depth, loss and loss-scale to *table.
template <class O>
void AppendLandmarkOptions(core::OptionTable<O>* table) {
  table->insert(table->end(),
                {{"min-parallax-deg", &O::min_parallax_deg, core::InRange(1e-6, 89.9),
                  "parallax for two-view triangulation, deg"},
                 {"min-depth", &O::min_depth, core::Positive(), "m"},
                 {"max-depth", &O::max_depth, core::CheckedAgainstAnotherField(), "m"},
                 {"loss",
                  core::Enum(&O::loss, {"huber", "cauchy", "none"}),
                  {},
                  "robust loss of the pixel residuals:"},
                 {"loss-scale", &O::loss_scale, core::InRange(1e-9, 1e6),
                  "where the loss bends, in units of the assumed pixel sigma"}});
}

/// max_depth in (min_depth, 1e9]: "max-depth must be in [...] (got v)" otherwise.
inline bool CheckDepthRange(double min_depth, double max_depth, std::string* why) {
  return core::CheckRange("max-depth", max_depth, min_depth * (1 + 1e-9), 1e9, why);
}

}  // namespace viomc::estimators
