/// An accuracy bound for a Monte-Carlo test from a documented reference run of the same setting.
#pragma once

#include <cmath>

namespace viomc::testing {

/// Mean and sample standard deviation of a metric over `trials` trials of a reference run whose
/// seeds are disjoint from the test's (so the test's trials are new draws of the same
/// distribution, not the reference's own).
struct ReferenceRun {
  double mean = 0.0;    ///< mean of the metric over the reference trials
  double stddev = 0.0;  ///< sample standard deviation (n - 1) over the reference trials
  int trials = 0;       ///< number of reference trials, > 1
};

/// Upper bound on the mean of the metric over `n` new trials: while the code is unchanged, that
/// mean minus the reference mean has standard deviation stddev * sqrt(1/n + 1/trials) (two
/// independent means of draws with the same spread), so the bound
///   mean + k stddev sqrt(1/n + 1/trials)
/// is exceeded with probability ~Phi(-k) (1.3e-3 for k = 3; the mean of 10 or more trials is
/// close to normal), and a change that raises the metric by more than k of those standard
/// errors fails the test.
inline double MeanBound(const ReferenceRun& reference, int n, double k = 3.0) {
  return reference.mean + k * reference.stddev * std::sqrt(1.0 / n + 1.0 / reference.trials);
}

}  // namespace viomc::testing
