/// A whole simulated scenario: the world shared by every trial of a sweep, and the sensor data of
/// one trial (docs/design.md section 3: trials differ only in IMU noise, bias and track
/// corruptions).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/types.h"
#include "simulation/corruption.h"
#include "simulation/imu.h"
#include "simulation/point_cloud.h"
#include "simulation/tracker.h"
#include "simulation/trajectory.h"

namespace viomc::simulation {

/// The camera-IMU extrinsics of XIVO's point-cloud configuration: R_bc = Rx(-pi/2), T_bc = 0.
core::Pose DefaultExtrinsics();

/// Everything that fixes the world; trials never change it.
struct WorldOptions {
  uint64_t world_seed = 0;  ///< seeds the streams "trajectory", "points" and "tracker"
  TrajectoryOptions trajectory;
  PointCloudOptions points;
  core::PinholeCamera camera;
  core::Pose g_bc = DefaultExtrinsics();  ///< camera in body: X_b = R_bc X_c + T_bc
  TrackerOptions tracker;
  Vec3 gravity_s() const { return trajectory.gravity_s; }

  /// Calls f(part) for each part with command-line options, in the order --help lists them.
  template <class Self, class F>
  static void ForEachTable(Self& self, F&& f) {
    f(self.trajectory);
    f(self.points);
    f(self.tracker);
  }

  /// True when every part is valid; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// The world: ground truth at every IMU tick, the point cloud, and the perfect tracks.
struct World {
  WorldOptions options;
  std::vector<TrajectorySample> trajectory;  ///< ticks 0..N
  std::vector<Vec3> points;
  std::vector<PerfectFrame> frames;  ///< ticks 0, 16, ..., <= N
};

/// Simulates the world from its options (deterministic in world_seed).
World MakeWorld(const WorldOptions& options);

/// The world on a given trajectory (ticks 0..N, e.g. SampleSplineTrajectory): the points and
/// tracks are drawn as MakeWorld draws them; options.trajectory.duration_s is set to N ticks.
World MakeWorldOnTrajectory(WorldOptions options, std::vector<TrajectorySample> trajectory);

/// Which trial: every trial stream is derived from (seed, stream name, setting, trial).
struct TrialKey {
  uint64_t seed = 0;
  uint64_t setting = 0;
  uint64_t trial = 0;
};

/// What differs between trials.
struct TrialOptions {
  ImuNoiseOptions imu;
  CorruptionOptions corruption;

  /// True when both parts are valid; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// The sensor data of one trial, exactly what every estimator of that trial is fed.
struct TrialData {
  ImuData imu;                             ///< samples at ticks 0..N-1, true biases at 0..N
  std::vector<core::FeatureFrame> frames;  ///< corrupted tracks, one per world frame
  TrialKey key;                            ///< the key it was made with (the start-state draw)
};

/// Synthesizes one trial's IMU (streams "imu_noise", "imu_bias") and corrupted tracks.
TrialData MakeTrial(const World& world, const TrialOptions& options, const TrialKey& key);

/// The ground-truth navigation state (pose, velocity, true biases) at every tick 0..N.
std::vector<core::NavState> GroundTruth(const World& world, const ImuData& imu);

}  // namespace viomc::simulation
