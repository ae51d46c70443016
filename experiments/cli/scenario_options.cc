#include "experiments/cli/scenario_options.h"

#include <cctype>
#include <charconv>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/errors.h"
#include "core/time.h"

namespace viomc::experiments {

void AddWorldOptions(po::options_description* desc, simulation::WorldOptions* world,
                     std::string* world_seed_text) {
  auto add = desc->add_options();
  add("world-seed", po::value(world_seed_text)->default_value("0"),
      "seed of the world: trajectory, point cloud, tracker order (integer >= 0)");
  simulation::WorldOptions::ForEachTable(*world,
                                         [desc](auto& part) { AddTableOptions(desc, &part); });
}

void AddTrialOptions(po::options_description* desc, simulation::TrialOptions* trial) {
  AddTableOptions(desc, &trial->corruption);
  AddTableOptions(desc, &trial->imu);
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

void AddScenarioOption(po::options_description* desc, std::string* scenario_dir) {
  desc->add_options()("scenario", po::value(scenario_dir),
                      "run on this scenario folder instead of a simulated world: imu.csv (the "
                      "true IMU, 400 Hz), tracks.csv (noise-free tracks the corruptions act on), "
                      "camera.yaml, imu.yaml, groundtruth_exact.csv or groundtruth.csv, else "
                      "start.csv (no metrics); as `viomc simulate --noise-free` writes it");
}

simulation::ScenarioFolder LoadScenario(const std::string& dir, const po::variables_map& vm,
                                        simulation::WorldOptions* world,
                                        simulation::TrialOptions* trial) {
  std::vector<std::string> names = {"world-seed"};
  simulation::WorldOptions::ForEachTable(*world, [&](const auto& part) {
    for (const auto& option : std::decay_t<decltype(part)>::Table()) names.push_back(option.name);
  });
  for (const std::string& name : names) {
    if (vm.count(name) && !vm[name].defaulted()) {
      throw core::InvalidInput("--" + name +
                               ": describes the simulated world; not with --scenario (the "
                               "folder's files fix the world)");
    }
  }
  simulation::ScenarioFolder scenario = simulation::ReadScenarioFolder(dir);
  *world = scenario.world.options;
  // What the manifest records: divided, so that a whole number of seconds stays whole (15, where
  // the world's own ToSeconds gives 15.000000000000002; nothing a trial computes reads it).
  world->trajectory.duration_s =
      static_cast<double>(scenario.world.trajectory.back().t_ns) / core::kNsPerSecond;
  for (const auto& option : core::ImuNoiseDensities::Table()) {
    if (vm.count(option.name) && !vm[option.name].defaulted()) continue;  // given: it wins
    if (const auto* field = std::get_if<double core::ImuNoiseDensities::*>(&option.field)) {
      trial->imu.*(*field) = scenario.imu.*(*field);
    }
  }
  return scenario;
}

std::string NoTruthNote(const simulation::ScenarioFolder& scenario, const std::string& dir) {
  if (scenario.has_truth) return "";
  return "no ground truth in " + dir +
         " (start.csv only): estimates are written, every accuracy and NEES metric is left "
         "empty\n";
}

}  // namespace viomc::experiments
