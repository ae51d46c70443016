/// Feeds a trial to an estimator in time order, as experiments::RunTrial does, with a callback
/// after every frame (for tests that inspect an estimator's internals between frames).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "estimators/estimator.h"
#include "simulation/scenario.h"

namespace viomc::testing {

/// The IMU samples up to `until_ns` (inclusive), each frame after the samples up to its time;
/// after_frame() after each frame. Returns the number of frames fed.
template <typename AfterFrame>
size_t FeedTrialUntil(const simulation::TrialData& trial, int64_t until_ns,
                      estimators::Estimator* estimator, AfterFrame after_frame) {
  size_t frame = 0;
  for (const core::ImuSample& s : trial.imu.samples) {
    if (s.t_ns > until_ns) break;
    estimator->AddImu(s);
    while (frame < trial.frames.size() && trial.frames[frame].t_ns <= s.t_ns) {
      estimator->AddFrame(trial.frames[frame++]);
      after_frame();
    }
  }
  return frame;
}

/// Every IMU sample, each frame after the samples up to its time; after_frame() after each frame.
/// Returns the number of frames fed.
template <typename AfterFrame>
size_t FeedTrial(const simulation::TrialData& trial, estimators::Estimator* estimator,
                 AfterFrame after_frame) {
  return FeedTrialUntil(trial, std::numeric_limits<int64_t>::max(), estimator, after_frame);
}

}  // namespace viomc::testing
