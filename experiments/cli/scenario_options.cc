#include "experiments/cli/scenario_options.h"

#include <cctype>
#include <charconv>

#include "core/errors.h"

namespace viomc::experiments {

void AddWorldOptions(po::options_description* desc, simulation::WorldOptions* world,
                     std::string* world_seed_text) {
  auto& t = world->trajectory;
  auto add = desc->add_options();
  add("world-seed", po::value(world_seed_text)->default_value("0"),
      "seed of the world: trajectory, point cloud, tracker order (integer >= 0)");
  add("duration", po::value(&t.duration_s)->default_value(t.duration_s),
      "trajectory length, s (whole 2.5 ms ticks)");
  add("sigma-alpha", po::value(&t.sigma_alpha)->default_value(t.sigma_alpha),
      "per-tick random-walk step of the linear acceleration, m/s^2");
  add("sigma-omega", po::value(&t.sigma_omega)->default_value(t.sigma_omega),
      "per-tick random-walk step of the angular velocity, rad/s");
  add("brake-accel", po::value(&t.brake_accel)->default_value(t.brake_accel),
      "position guard: inward acceleration when a wall is within braking distance, m/s^2 "
      "(0: the flip rule alone)");
  add("num-points", po::value(&world->points.num_points)->default_value(world->points.num_points),
      "points in the cloud");
  add("min-tracked",
      po::value(&world->tracker.min_tracked)->default_value(world->tracker.min_tracked),
      "start new tracks when fewer than this are tracked");
  add("max-tracked",
      po::value(&world->tracker.max_tracked)->default_value(world->tracker.max_tracked),
      "at most this many tracks at once");
}

void AddTrialOptions(po::options_description* desc, simulation::TrialOptions* trial) {
  auto& imu = trial->imu;
  auto& c = trial->corruption;
  auto add = desc->add_options();
  add("sigma-px", po::value(&c.sigma_px)->default_value(c.sigma_px),
      "Gaussian pixel noise std sigma_p, px");
  add("drift-px", po::value(&c.drift_px)->default_value(c.drift_px),
      "per-frame track drift std sigma_b, px/frame");
  add("attribution", po::value(&c.attribution)->default_value(c.attribution),
      "fraction eta of tracked features misattributed per frame, 0..1");
  add("accelerometer-noise-density",
      po::value(&imu.accelerometer_noise_density)->default_value(imu.accelerometer_noise_density),
      "m/s^2/sqrt(Hz)");
  add("accelerometer-random-walk",
      po::value(&imu.accelerometer_random_walk)->default_value(imu.accelerometer_random_walk),
      "m/s^3/sqrt(Hz)");
  add("gyroscope-noise-density",
      po::value(&imu.gyroscope_noise_density)->default_value(imu.gyroscope_noise_density),
      "rad/s/sqrt(Hz)");
  add("gyroscope-random-walk",
      po::value(&imu.gyroscope_random_walk)->default_value(imu.gyroscope_random_walk),
      "rad/s^2/sqrt(Hz)");
}

uint64_t ParseSeed(const std::string& text, const std::string& option) {
  uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])) ||
      result.ec != std::errc() || result.ptr != end) {
    throw core::InvalidInput("--" + option + ": '" + text + "' is not a whole number in [0, 2^64)");
  }
  return value;
}

void FinishWorldOptions(const std::string& world_seed_text, simulation::WorldOptions* world) {
  world->world_seed = ParseSeed(world_seed_text, "world-seed");
  std::string why;
  if (!world->IsValid(&why)) throw core::InvalidInput("--" + why);
}

void FinishTrialOptions(const simulation::TrialOptions& trial) {
  std::string why;
  if (!trial.IsValid(&why)) throw core::InvalidInput("--" + why);
}

}  // namespace viomc::experiments
