#include "simulation/scenario.h"

#include <cmath>
#include <utility>

#include "core/time.h"

namespace viomc::simulation {

core::Pose DefaultExtrinsics() {
  core::Pose g_bc;
  g_bc.R = core::Exp(Vec3(-M_PI / 2, 0, 0));
  return g_bc;
}

bool WorldOptions::IsValid(std::string* why) const {
  return trajectory.IsValid(why) && points.IsValid(why) && camera.IsValid(why) &&
         tracker.IsValid(why);
}

bool TrialOptions::IsValid(std::string* why) const {
  return imu.IsValid(why) && corruption.IsValid(why);
}

World MakeWorld(const WorldOptions& options) {
  core::RandomStream trajectory_rng(options.world_seed, "trajectory");
  return MakeWorldOnTrajectory(options, SimulateTrajectory(options.trajectory, &trajectory_rng));
}

World MakeWorldOnTrajectory(WorldOptions options, std::vector<TrajectorySample> trajectory) {
  World world;
  if (!trajectory.empty()) {
    options.trajectory.duration_s = core::ToSeconds(trajectory.back().t_ns);
  }
  world.options = options;
  world.trajectory = std::move(trajectory);
  core::RandomStream points_rng(options.world_seed, "points");
  core::RandomStream tracker_rng(options.world_seed, "tracker");
  world.points = MakePointCloud(options.points, &points_rng);
  world.frames = TrackPoints(world.trajectory, world.points, options.camera, options.g_bc,
                             options.tracker, &tracker_rng);
  return world;
}

TrialData MakeTrial(const World& world, const TrialOptions& options, const TrialKey& key) {
  TrialData data;
  data.key = key;
  core::RandomStream noise(key.seed, "imu_noise", key.setting, key.trial);
  core::RandomStream bias(key.seed, "imu_bias", key.setting, key.trial);
  data.imu = SynthesizeImu(world.trajectory, options.imu, &noise, &bias);
  TrackCorruptor corruptor(options.corruption, key.seed, key.setting, key.trial);
  data.frames.reserve(world.frames.size());
  for (const PerfectFrame& perfect : world.frames) {
    core::FeatureFrame frame;
    frame.t_ns = perfect.t_ns;
    frame.features.reserve(perfect.observations.size());
    for (const auto& o : perfect.observations) frame.features.push_back({o.track_id, o.uv});
    corruptor.Apply(&frame);
    data.frames.push_back(std::move(frame));
  }
  return data;
}

std::vector<core::NavState> GroundTruth(const World& world, const ImuData& imu) {
  std::vector<core::NavState> truth(world.trajectory.size());
  for (size_t k = 0; k < truth.size(); ++k) {
    const TrajectorySample& s = world.trajectory[k];
    truth[k] = {s.t_ns,
                s.R_sb,
                s.T_sb,
                s.V_sb,
                k < imu.b_g.size() ? imu.b_g[k] : Vec3::Zero(),
                k < imu.b_a.size() ? imu.b_a[k] : Vec3::Zero()};
  }
  return truth;
}

}  // namespace viomc::simulation
