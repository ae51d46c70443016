/// The manifest of a sweep folder (manifest.json): the resolved configuration, preset, settings,
/// seeds, program version and shard (docs/design.md sections 7 and 10).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "experiments/sweep_presets.h"

namespace viomc::experiments {

/// The manifest of a sweep folder.
struct Manifest {
  std::string program_version;
  std::string git_commit;  ///< "" when unknown
  std::string preset;
  /// Every option that can change a result, by its command-line name, as canonical text.
  std::map<std::string, std::string> configuration;
  std::vector<SweepSetting> settings;
  std::vector<std::string> estimators;
  int trials = 0;
  /// world_seed: the simulated world's seed; 0 and not written for a --scenario sweep.
  uint64_t seed = 0, world_seed = 0;
  int shard = 0, num_shards = 1;
  /// The --scenario folder the sweep ran on ("" for a simulated world); information only: its
  /// files are compared through configuration["scenario-checksum"], so that a copy elsewhere (a
  /// shard on another machine) still resumes and merges.
  std::string scenario;

  /// manifest.json text (deterministic).
  std::string ToJson() const;
  /// Parses manifest.json text; throws core::InvalidInput naming `where`.
  static Manifest FromJson(const std::string& text, const std::string& where);
};

/// "" when both configurations agree, else the first differing option, e.g.
/// "--duration is 4 there, 5 here".
std::string ConfigurationDifference(const std::map<std::string, std::string>& there,
                                    const std::map<std::string, std::string>& here);

/// The manifest's path inside a sweep folder.
std::string ManifestPath(const std::string& dir);

}  // namespace viomc::experiments
