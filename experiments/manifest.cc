#include "experiments/manifest.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::experiments {

using core::InvalidInput;

namespace {

/// Throws InvalidInput naming `where` unless lo <= value <= hi.
void CheckCount(long long value, long long lo, long long hi, const std::string& where,
                const char* what) {
  if (value < lo || value > hi) {
    throw InvalidInput(where + ": " + what + " must be in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "] (got " + std::to_string(value) + ")");
  }
}

/// j[key] as an integer in [lo, hi]; a fraction, a text or a number out of range throws.
long long IntegerAt(const nlohmann::json& j, const char* key, long long lo, long long hi,
                    const std::string& where) {
  const nlohmann::json& v = j.at(key);
  const bool fits = v.is_number_integer() &&
                    (!v.is_number_unsigned() || v.get<uint64_t>() <= static_cast<uint64_t>(hi));
  if (!fits)
    throw InvalidInput(where + ": " + key + " must be an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
  const long long value = v.get<long long>();
  CheckCount(value, lo, hi, where, key);
  return value;
}

/// j[key] as a non-negative 64-bit integer (a seed).
uint64_t SeedAt(const nlohmann::json& j, const char* key, const std::string& where) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_unsigned()) {
    throw InvalidInput(where + ": " + key + " must be an integer >= 0");
  }
  return v.get<uint64_t>();
}

/// The checks of what a manifest's numbers and names may be: everything read from the file that
/// becomes a file name, a CSV field or the size of the work is bounded before any is done.
void CheckManifest(const Manifest& m, const std::string& where) {
  core::CheckSafeName(m.program_version, where, "version");
  if (!m.git_commit.empty()) core::CheckSafeName(m.git_commit, where, "git_commit");
  core::CheckSafeName(m.preset, where, "preset");
  CheckCount(static_cast<long long>(m.estimators.size()), 1, 1000, where, "the estimator count");
  std::set<std::string> names;
  for (const std::string& e : m.estimators) {
    core::CheckSafeName(e, where, "estimator");
    if (!names.insert(e).second) throw InvalidInput(where + ": estimator '" + e + "' twice");
  }
  CheckCount(m.trials, 2, 1000000, where, "trials");
  CheckCount(m.num_shards, 1, 1000000, where, "num_shards");
  CheckCount(m.shard, 0, m.num_shards - 1, where, "shard");
  CheckCount(static_cast<long long>(m.settings.size()), 1, 10000, where, "the setting count");
  CheckCount(static_cast<long long>(m.settings.size()) * m.trials, 2, 100000000, where,
             "the (setting, trial) count");
  std::set<std::string> setting_names;
  std::set<int> indices;
  for (const SweepSetting& s : m.settings) {
    core::CheckSafeName(s.name, where, "setting name");
    CheckCount(s.index, 0, 1000000, where, "a setting's index");
    if (!setting_names.insert(s.name).second || !indices.insert(s.index).second) {
      throw InvalidInput(where + ": setting " + s.name + " (index " + std::to_string(s.index) +
                         ") is listed twice");
    }
  }
  for (const auto& [key, value] : m.configuration) {
    core::CheckSafeName(key, where, "configuration option");
  }
}

}  // namespace

std::string Manifest::ToJson() const {
  nlohmann::ordered_json j;
  j["program"] = "viomc sweep";
  j["version"] = program_version;
  j["git_commit"] = git_commit;
  j["preset"] = preset;
  j["estimators"] = estimators;
  j["trials"] = trials;
  j["seed"] = seed;
  if (scenario.empty()) j["world_seed"] = world_seed;  // a scenario's files fix its world
  j["shard"] = shard;
  j["num_shards"] = num_shards;
  if (!scenario.empty()) j["scenario"] = scenario;  // absent for a simulated world
  j["stats_fixed_point"] = "integers in units of 2^-72";
  nlohmann::ordered_json config = nlohmann::ordered_json::object();
  for (const auto& [key, value] : configuration) config[key] = value;
  j["configuration"] = config;
  nlohmann::ordered_json settings_json = nlohmann::ordered_json::array();
  for (const SweepSetting& s : settings) {
    nlohmann::ordered_json o;
    o["index"] = s.index;
    o["name"] = s.name;
    o["experiment"] = s.experiment;
    o["sigma_px"] = s.sigma_px;
    o["drift_px"] = s.drift_px;
    o["attribution"] = s.attribution;
    o["assumed_sigma_px"] = s.assumed_sigma_px;
    settings_json.push_back(o);
  }
  j["settings"] = settings_json;
  return j.dump(2) + "\n";
}

Manifest Manifest::FromJson(const std::string& text, const std::string& where) {
  Manifest m;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.at("program").get<std::string>() != "viomc sweep") {
      throw InvalidInput(where + ": not a viomc sweep manifest");
    }
    m.program_version = j.at("version").get<std::string>();
    m.git_commit = j.at("git_commit").get<std::string>();
    m.preset = j.at("preset").get<std::string>();
    m.estimators = j.at("estimators").get<std::vector<std::string>>();
    if (m.estimators.empty()) throw InvalidInput(where + ": the sweep names no estimator");
    m.trials = static_cast<int>(IntegerAt(j, "trials", 2, 1000000, where));
    m.seed = SeedAt(j, "seed", where);
    if (!j.contains("scenario")) m.world_seed = SeedAt(j, "world_seed", where);
    m.num_shards = static_cast<int>(IntegerAt(j, "num_shards", 1, 1000000, where));
    m.shard = static_cast<int>(IntegerAt(j, "shard", 0, m.num_shards - 1, where));
    if (j.contains("scenario")) m.scenario = j.at("scenario").get<std::string>();
    for (const auto& [key, value] : j.at("configuration").items()) {
      m.configuration[key] = value.get<std::string>();
    }
    for (const auto& o : j.at("settings")) {
      SweepSetting s;
      s.index = static_cast<int>(IntegerAt(o, "index", 0, 1000000, where));
      s.name = o.at("name").get<std::string>();
      if (!o.contains("experiment")) {
        throw InvalidInput(where + ": setting " + s.name +
                           " names no experiment (an older viomc wrote it; run the sweep again)");
      }
      s.experiment = o.at("experiment").get<std::string>();
      const std::vector<std::string> experiments = ExperimentNames();
      if (std::find(experiments.begin(), experiments.end(), s.experiment) == experiments.end()) {
        std::string valid;
        for (const std::string& e : experiments) valid += (valid.empty() ? "" : ", ") + e;
        throw InvalidInput(where + ": setting " + s.name + ": unknown experiment '" + s.experiment +
                           "' (valid: " + valid + ")");
      }
      s.sigma_px = o.at("sigma_px").get<double>();
      s.drift_px = o.at("drift_px").get<double>();
      s.attribution = o.at("attribution").get<double>();
      s.assumed_sigma_px = o.at("assumed_sigma_px").get<double>();
      m.settings.push_back(s);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(where + ": " + e.what());
  }
  CheckManifest(m, where);
  return m;
}

std::string ConfigurationDifference(const std::map<std::string, std::string>& there,
                                    const std::map<std::string, std::string>& here) {
  for (const auto& [key, value] : here) {
    const auto it = there.find(key);
    if (it == there.end()) return "--" + key + " is not set there (" + value + " here)";
    if (it->second != value) {
      return "--" + key + " is " + it->second + " there, " + value + " here";
    }
  }
  for (const auto& [key, value] : there) {
    if (!here.count(key)) return "--" + key + " is " + value + " there, unknown here";
  }
  return "";
}

std::string ManifestPath(const std::string& dir) { return dir + "/manifest.json"; }

}  // namespace viomc::experiments
