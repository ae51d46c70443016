/// A gate test's trial: the default world at 1 px with one landmark's pixel moved far off in a
/// few consecutive frames, fed to an estimator (shared by the EKF's and the smoother's tests of
/// gate_frames_to_end_track).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "simulation/scenario.h"
#include "tests/testing/feed_trial.h"

namespace viomc::testing {

/// What became of the displaced track.
struct DisplacedTrack {
  bool tracked_after = false;  ///< the estimator still follows it three frames after the last
  int64_t rejections = 0;      ///< the estimator's gating_rejections then
};

/// make(world, trial) returns a new initialized estimator, tracked(estimator, track) whether it
/// follows that track (its feature or landmark is in the state and still updated). The track is
/// the first of frame 50 (2 s) that the estimator follows after the clean frames 0-49 and that
/// is seen up to frame 53 + bad_frames; its pixel is moved 40 px in frames 50 .. 49 + bad_frames
/// and the displaced trial is fed up to that last frame.
template <typename Make, typename Tracked>
DisplacedTrack FeedDisplacedTrack(int bad_frames, Make make, Tracked tracked) {
  const simulation::World world = simulation::MakeWorld(simulation::WorldOptions{});
  simulation::TrialData trial = simulation::MakeTrial(world, simulation::TrialOptions{}, {});
  const size_t first = 50, last = first + bad_frames + 3;
  const auto seen_until_last = [&](int64_t track) {
    for (size_t k = first; k <= last; ++k) {
      const auto& f = trial.frames[k].features;
      if (std::none_of(f.begin(), f.end(), [&](const auto& o) { return o.track_id == track; })) {
        return false;
      }
    }
    return true;
  };
  int64_t track = -1;
  {
    auto clean = make(world, trial);
    FeedTrialUntil(trial, trial.frames[first - 1].t_ns, clean.get(), [] {});
    for (const core::FeatureObservation& o : trial.frames[first].features) {
      if (track < 0 && tracked(*clean, o.track_id) && seen_until_last(o.track_id)) {
        track = o.track_id;
      }
    }
  }
  EXPECT_GE(track, 0) << "no followed track is seen from frame " << first << " to " << last;
  for (int k = 0; k < bad_frames; ++k) {
    for (core::FeatureObservation& o : trial.frames[first + k].features) {
      if (o.track_id == track) o.uv.x() += 40.0;
    }
  }
  auto estimator = make(world, trial);
  const size_t fed = FeedTrialUntil(trial, trial.frames[last].t_ns, estimator.get(), [] {});
  EXPECT_EQ(fed, last + 1);
  DisplacedTrack out;
  out.tracked_after = tracked(*estimator, track);
  out.rejections = estimator->Stats().gating_rejections;
  return out;
}

}  // namespace viomc::testing
