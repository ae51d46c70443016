/// A gate test's trial: the default world at 1 px with one landmark's pixel moved far off in a
/// few consecutive frames, fed to an estimator (shared by the EKF's and the smoother's tests of
/// gate_frames_to_end_track).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "experiments/trial_runner.h"
#include "simulation/scenario.h"
#include "tests/testing/feed_trial.h"

namespace viomc::testing {

/// What became of the displaced track.
struct DisplacedTrack {
  bool tracked_after = false;  ///< the estimator still follows it three frames after the last
  int64_t rejections = 0;      ///< the estimator's gating_rejections then
};

/// An estimator E(sensors, options) on the default world at 1 px, started at the truth with the
/// runner's prior; tracked(estimator, track) says whether it follows that track (its feature or
/// landmark is in the state and still updated). The track is the first of frame 50 (2 s) that
/// the estimator follows after the clean frames 0-49 and that is seen up to frame
/// 53 + bad_frames; its pixel is moved 40 px in frames 50 .. 49 + bad_frames and the displaced
/// trial is fed up to that last frame.
template <typename E, typename Options, typename Tracked>
DisplacedTrack FeedDisplacedTrack(const Options& options, int bad_frames, Tracked tracked) {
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
  const auto make = [&] {
    auto estimator = std::make_unique<E>(
        experiments::SensorsFor(world.options, simulation::TrialOptions{}, 1.0), options);
    estimator->Initialize(simulation::GroundTruth(world, trial.imu)[0],
                          experiments::RunOptions{}.Prior());
    return estimator;
  };
  int64_t track = -1;
  {
    auto clean = make();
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
  auto estimator = make();
  const size_t fed = FeedTrialUntil(trial, trial.frames[last].t_ns, estimator.get(), [] {});
  EXPECT_EQ(fed, last + 1);
  DisplacedTrack out;
  out.tracked_after = tracked(*estimator, track);
  out.rejections = estimator->Stats().gating_rejections;
  return out;
}

/// The rule of gate_frames_to_end_track (EKF and smoother alike), checked with
/// FeedDisplacedTrack<E>(options with the N under test, bad_frames, tracked): with 1 (XIVO's
/// rule) one displaced frame ends the track; with 2 one frame does not (the clean frames after
/// it reset the count) and two in a row do; with 0 three do not. Every displaced frame is
/// counted as a rejection. The options' own value of N does not matter.
template <typename E, typename Options, typename Tracked>
void ExpectTheGateEndsATrackAfterItsFramesToEndInARow(Options options, Tracked tracked) {
  const auto feed = [&](const Options& o, int bad_frames) {
    return FeedDisplacedTrack<E>(o, bad_frames, tracked);
  };
  options.gate_frames_to_end_track = 1;
  const DisplacedTrack clean = feed(options, 0);
  EXPECT_TRUE(clean.tracked_after);
  const DisplacedTrack ended = feed(options, 1);
  EXPECT_FALSE(ended.tracked_after);
  EXPECT_GT(ended.rejections, clean.rejections);
  options.gate_frames_to_end_track = 2;
  const DisplacedTrack once = feed(options, 1);
  EXPECT_TRUE(once.tracked_after);
  EXPECT_GT(once.rejections, clean.rejections);
  EXPECT_FALSE(feed(options, 2).tracked_after);
  options.gate_frames_to_end_track = 0;
  const DisplacedTrack never = feed(options, 3);
  EXPECT_TRUE(never.tracked_after);
  EXPECT_GE(never.rejections, clean.rejections + 3);
}

}  // namespace viomc::testing
