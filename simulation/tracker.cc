#include "simulation/tracker.h"

#include <algorithm>
#include <unordered_map>

#include "core/time.h"
#include "core/validation.h"

namespace viomc::simulation {

const core::OptionTable<TrackerOptions>& TrackerOptions::Table() {
  using O = TrackerOptions;
  static const core::OptionTable<TrackerOptions> table = {
      {"min-tracked", &O::min_tracked, core::CheckedAgainstAnotherField(),
       "start new tracks when fewer than this are tracked"},
      {"max-tracked", &O::max_tracked, core::InRange(1, 100000),
       "at most this many tracks at once"},
  };
  return table;
}

bool TrackerOptions::IsValid(std::string* why) const {
  return core::CheckOptions(Table(), *this, why) &&
         core::CheckRange("min-tracked", min_tracked, 0, max_tracked, why) &&
         core::CheckPositive("min-depth", min_depth, why);
}

core::Pose CameraPose(const TrajectorySample& s, const core::Pose& g_bc) {
  return core::Pose{s.R_sb, s.T_sb} * g_bc;
}

std::vector<PerfectFrame> TrackPoints(const std::vector<TrajectorySample>& trajectory,
                                      const std::vector<Vec3>& points,
                                      const core::PinholeCamera& camera, const core::Pose& g_bc,
                                      const TrackerOptions& options, core::RandomStream* rng) {
  std::vector<PerfectFrame> frames;
  std::unordered_map<int, int64_t> track_of_point;  // tracked point -> its track id
  int64_t next_track_id = 0;
  std::vector<Vec2> uv(points.size());
  std::vector<char> visible(points.size());
  for (size_t k = 0; k < trajectory.size(); k += core::kImuTicksPerFrame) {
    const core::Pose g_cs = CameraPose(trajectory[k], g_bc).Inverse();
    for (size_t i = 0; i < points.size(); ++i) {
      const Vec3 X_c = g_cs * points[i];
      visible[i] = 0;
      if (X_c.z() <= options.min_depth) continue;
      uv[i] = camera.Project(X_c);
      visible[i] = camera.InImage(uv[i]);
    }
    // Tracks of points that left view end.
    std::unordered_map<int, int64_t> kept;
    for (const auto& [point, track] : track_of_point) {
      if (visible[point]) kept.emplace(point, track);
    }
    track_of_point.swap(kept);
    if (static_cast<int>(track_of_point.size()) < options.min_tracked) {
      std::vector<int> candidates;
      for (size_t i = 0; i < points.size(); ++i) {
        if (visible[i] && !track_of_point.count(static_cast<int>(i))) {
          candidates.push_back(static_cast<int>(i));
        }
      }
      rng->Shuffle(&candidates);
      for (int point : candidates) {
        if (static_cast<int>(track_of_point.size()) >= options.max_tracked) break;
        track_of_point.emplace(point, next_track_id++);
      }
    }
    PerfectFrame frame;
    frame.tick = static_cast<int64_t>(k);
    frame.t_ns = trajectory[k].t_ns;
    frame.observations.reserve(track_of_point.size());
    for (const auto& [point, track] : track_of_point) {
      frame.observations.push_back({track, point, uv[point]});
    }
    std::sort(frame.observations.begin(), frame.observations.end(),
              [](const PerfectObservation& a, const PerfectObservation& b) {
                return a.track_id < b.track_id;
              });
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace viomc::simulation
