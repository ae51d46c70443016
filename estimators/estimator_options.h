/// The options of every estimator, one struct each, as MakeEstimator takes them.
#pragma once

#include <string>

#include "estimators/batch/batch_options.h"
#include "estimators/ekf/ekf_options.h"
#include "estimators/swf/swf_options.h"

namespace viomc::estimators {

/// Options of all estimators; each one reads its own member.
struct EstimatorOptions {
  ekf::EkfOptions ekf;
  swf::SwfOptions swf;
  batch::BatchOptions batch;

  /// Calls f(name, title, member) for each estimator's options, in EstimatorNames() order. Each
  /// member's type has Table() and IsValid(); its options are --NAME.OPTION on the command line,
  /// OPTION in the INI section [NAME] and in the manifest, under the --help heading TITLE.
  template <class Self, class F>
  static void ForEach(Self& self, F&& f) {
    f("ekf", "EKF", self.ekf);
    f("swf", "sliding-window smoother", self.swf);
    f("batch", "full-batch smoother", self.batch);
  }

  /// True when every member is valid; otherwise says why (the message starts with the option,
  /// prefixed by the estimator, e.g. "ekf.max-features ...").
  bool IsValid(std::string* why) const;
};

}  // namespace viomc::estimators
