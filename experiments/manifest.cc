#include "experiments/manifest.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace viomc::experiments {

using core::InvalidInput;

std::string Manifest::ToJson() const {
  nlohmann::ordered_json j;
  j["program"] = "viomc sweep";
  j["version"] = program_version;
  j["git_commit"] = git_commit;
  j["preset"] = preset;
  j["estimators"] = estimators;
  j["trials"] = trials;
  j["seed"] = seed;
  j["world_seed"] = world_seed;
  j["shard"] = shard;
  j["num_shards"] = num_shards;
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
    m.trials = j.at("trials").get<int>();
    m.seed = j.at("seed").get<uint64_t>();
    m.world_seed = j.at("world_seed").get<uint64_t>();
    m.shard = j.at("shard").get<int>();
    m.num_shards = j.at("num_shards").get<int>();
    for (const auto& [key, value] : j.at("configuration").items()) {
      m.configuration[key] = value.get<std::string>();
    }
    for (const auto& o : j.at("settings")) {
      SweepSetting s;
      s.index = o.at("index").get<int>();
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
