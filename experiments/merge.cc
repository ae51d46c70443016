#include "experiments/merge.h"

#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "core/folders.h"
#include "core/text_io.h"
#include "experiments/sweep_folder.h"

namespace viomc::experiments {

namespace fs = std::filesystem;
using core::InvalidInput;

std::string MergeResult::BriefReport() const {
  std::ostringstream out;
  out << "merged " << shards << " shards, " << units << " (setting, trial) units\n";
  for (const SettingSummary& s : summaries) out << "  " << s.BriefReport() << "\n";
  for (const EstimatorTiming& t : timings) out << "  " << t.BriefReport() << "\n";
  return out.str();
}

MergeResult MergeShards(const std::string& out_dir, const std::vector<std::string>& shard_dirs) {
  if (shard_dirs.empty()) throw InvalidInput("merge: give the shard folders to merge");
  std::vector<Manifest> manifests;
  std::vector<core::FolderLock> locks;  // no sweep may write a shard while it is merged
  for (const std::string& d : shard_dirs) {
    std::error_code ec;
    if (!fs::exists(ManifestPath(d), ec)) {
      throw InvalidInput(d + ": not a sweep folder (no manifest.json)");
    }
    locks.push_back(LockSweepFolder(d, "shards", true));
    manifests.push_back(Manifest::FromJson(core::ReadFile(ManifestPath(d)), ManifestPath(d)));
  }
  const Manifest& first = manifests[0];
  const int n = first.num_shards;
  std::vector<std::string> by_shard(n);
  for (size_t i = 0; i < manifests.size(); ++i) {
    const std::string diff =
        ConfigurationDifference(first.configuration, manifests[i].configuration);
    if (!diff.empty()) {
      throw InvalidInput(shard_dirs[i] + ": another configuration than " + shard_dirs[0] + ": " +
                         diff);
    }
    if (manifests[i].program_version != first.program_version ||
        manifests[i].git_commit != first.git_commit) {
      // Byte identity with one run holds only for the same code: refuse rather than pick one.
      throw InvalidInput(shard_dirs[i] + ": written by viomc " + manifests[i].program_version +
                         " (commit " + manifests[i].git_commit + "), " + shard_dirs[0] + " by " +
                         first.program_version + " (commit " + first.git_commit +
                         "); run every shard with one program");
    }
    if (manifests[i].num_shards != n) {
      throw InvalidInput(shard_dirs[i] + ": is one of " + std::to_string(manifests[i].num_shards) +
                         " shards, " + shard_dirs[0] + " one of " + std::to_string(n));
    }
    const int s = manifests[i].shard;
    if (!by_shard[s].empty()) {
      throw InvalidInput(shard_dirs[i] + " and " + by_shard[s] + " are both shard " +
                         std::to_string(s) + " of " + std::to_string(n));
    }
    by_shard[s] = shard_dirs[i];
  }
  std::string missing;
  for (int s = 0; s < n; ++s) {
    if (by_shard[s].empty()) missing += (missing.empty() ? "" : ", ") + std::to_string(s);
  }
  if (!missing.empty()) {
    throw InvalidInput("merge: missing shard(s) " + missing + " of " + std::to_string(n) +
                       " (shards are numbered from 0)");
  }
  if (!EmptyOrMissing(out_dir)) {
    throw InvalidInput("--out: '" + out_dir + "' exists and is not empty");
  }
  // Every shard must be complete before anything is written.
  const int num_settings = static_cast<int>(first.settings.size());
  for (int s = 0; s < n; ++s) {
    const auto units = ShardUnits(num_settings, first.trials, s, n);
    std::vector<std::set<int>> done(num_settings);
    for (int p = 0; p < num_settings; ++p) {
      done[p] =
          LoadSettingResults(by_shard[s], first.settings[p].index, first.estimators).trials_done;
    }
    int absent = 0;
    for (const auto& [p, t] : units) absent += !done[p].count(t);
    if (absent > 0) {
      throw InvalidInput(by_shard[s] + " (shard " + std::to_string(s) + " of " + std::to_string(n) +
                         ") misses " + std::to_string(absent) + " of " +
                         std::to_string(units.size()) +
                         " trials; finish it with the same command and --resume");
    }
  }
  Manifest merged = first;
  merged.shard = 0;
  merged.num_shards = 1;
  const std::string created_parents = core::CreateParents(core::NormalFolderPath(out_dir));
  core::FolderLock out_lock;
  try {
    out_lock = CreateSweepFolder(out_dir, merged.ToJson(), "out");
  } catch (...) {
    core::RemoveCreatedParents(core::NormalFolderPath(out_dir), created_parents);
    throw;
  }
  MergeResult result;
  result.shards = n;
  try {
    for (const SweepSetting& setting : first.settings) {
      SettingResults all;
      all.setting_index = setting.index;
      all.estimators = first.estimators;
      all.sums.resize(first.estimators.size());
      for (int s = 0; s < n; ++s) {
        all.Merge(LoadSettingResults(by_shard[s], setting.index, first.estimators), by_shard[s]);
      }
      for (int t = 0; t < first.trials; ++t) {
        if (!all.trials_done.count(t)) {
          throw InvalidInput("merge: trial " + std::to_string(t) + " of setting " + setting.name +
                             " is in no shard");
        }
      }
      result.units += static_cast<int>(all.trials_done.size());
      core::WriteFileAtomic(SettingStatePath(out_dir, setting.index), SerializeSettingResults(all));
    }
    result.summaries = WriteResultFiles(out_dir, merged, true);
    result.timings = AppendTimingMedians(out_dir, merged);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(out_dir, ec);  // created above by this merge: leave nothing partial
    core::RemoveCreatedParents(core::NormalFolderPath(out_dir), created_parents);
    throw;
  }
  return result;
}

}  // namespace viomc::experiments
