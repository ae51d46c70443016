/// Feeds a trial to an estimator in time order, as experiments::RunTrial does, with a callback
/// after every frame (for tests that inspect an estimator's internals between frames).
#pragma once

#include <cstddef>

#include "estimators/estimator.h"
#include "simulation/scenario.h"

namespace viomc::testing {

/// Every IMU sample, each frame after the samples up to its time; after_frame() after each frame.
/// Returns the number of frames fed.
template <typename AfterFrame>
size_t FeedTrial(const simulation::TrialData& trial, estimators::Estimator* estimator,
                 AfterFrame after_frame) {
  size_t frame = 0;
  for (const core::ImuSample& s : trial.imu.samples) {
    estimator->AddImu(s);
    while (frame < trial.frames.size() && trial.frames[frame].t_ns <= s.t_ns) {
      estimator->AddFrame(trial.frames[frame++]);
      after_frame();
    }
  }
  return frame;
}

}  // namespace viomc::testing
