/// The perfect "tracker": bookkeeping of which visible points carry tracks (docs/design.md section
/// 3).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/option_table.h"
#include "core/random.h"
#include "core/so3.h"
#include "simulation/trajectory.h"

namespace viomc::simulation {

/// Options of the bookkeeping tracker; defaults give the paper's "250-500 visible features".
struct TrackerOptions {
  int min_tracked = 250;   ///< below this many tracks, new ones start, [0, max_tracked]
  int max_tracked = 500;   ///< at most this many tracks at once, [1, 100000]
  double min_depth = 0.1;  ///< a point is visible only deeper than this in the camera, m, > 0

  /// The command-line options' names, fields, ranges and help (tracker.cc).
  static const core::OptionTable<TrackerOptions>& Table();
  /// True when the counts and depth are in range; otherwise says why.
  bool IsValid(std::string* why) const;
};

using core::Vec2;

/// One track's perfect observation in one frame.
struct PerfectObservation {
  int64_t track_id = 0;    ///< new id each time a point (re-)enters tracking
  int point_id = 0;        ///< index into the point cloud
  Vec2 uv = Vec2::Zero();  ///< pi(X_c), px
};

/// The tracker's output at one camera frame, before any corruption.
struct PerfectFrame {
  int64_t t_ns = 0;
  int64_t tick = 0;                              ///< IMU tick of the frame (a multiple of 16)
  std::vector<PerfectObservation> observations;  ///< sorted by track id
};

/// Runs the bookkeeping over the frames (every 16th tick of `trajectory`, tick 0 included): a
/// visible point keeps its track while visible; when fewer than min_tracked are tracked, untracked
/// visible points start tracks in the seeded random order of `rng` until max_tracked; a point that
/// leaves view ends its track, and a later return starts a new track id.
/// Visibility: depth in camera > min_depth and the projection inside the image.
std::vector<PerfectFrame> TrackPoints(const std::vector<TrajectorySample>& trajectory,
                                      const std::vector<Vec3>& points,
                                      const core::PinholeCamera& camera, const core::Pose& g_bc,
                                      const TrackerOptions& options, core::RandomStream* rng);

/// Camera pose g_sc = g_sb * g_bc at a trajectory sample.
core::Pose CameraPose(const TrajectorySample& s, const core::Pose& g_bc);

}  // namespace viomc::simulation
