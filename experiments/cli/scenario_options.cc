#include "experiments/cli/scenario_options.h"

#include <cctype>
#include <charconv>

#include "core/errors.h"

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

}  // namespace viomc::experiments
