/// The default world, its trial at sigma_px = 1 and the sensors the estimators assume: the inputs
/// every benchmark of viomc_bench shares (built once per program, on first use).
#pragma once

#include "estimators/estimator.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"

namespace viomc::bench {

/// The default world (WorldOptions{}).
inline const simulation::World& DefaultWorld() {
  static const simulation::World world = simulation::MakeWorld(simulation::WorldOptions{});
  return world;
}

/// Trial options with 1 px of white pixel noise and nothing else corrupted.
inline simulation::TrialOptions OnePixel() {
  simulation::TrialOptions o;
  o.corruption.sigma_px = 1.0;
  return o;
}

/// Trial {0, 0, 0} of the default world at OnePixel().
inline const simulation::TrialData& DefaultTrial() {
  static const simulation::TrialData trial =
      simulation::MakeTrial(DefaultWorld(), OnePixel(), {0, 0, 0});
  return trial;
}

/// The sensors of the default world, assuming sigma_px = 1.
inline estimators::SensorModel Sensors() {
  return experiments::SensorsFor(DefaultWorld().options, OnePixel(), 1.0);
}

}  // namespace viomc::bench
