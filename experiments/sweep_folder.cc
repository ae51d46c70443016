#include "experiments/sweep_folder.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/errors.h"
#include "core/text_io.h"
#include "experiments/checkpoint.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using core::InvalidInput;

void RemoveStaleTemporaries(const std::string& dir) {
  std::error_code ec;
  for (const std::string& folder : {dir, dir + "/state", dir + "/stats"}) {
    if (!fs::is_directory(folder, ec)) continue;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      if (entry.path().filename().string().find(".tmp-") != std::string::npos) {
        fs::remove(entry.path(), ec);
      }
    }
  }
}

}  // namespace

std::vector<std::pair<int, int>> ShardUnits(int settings, int trials, int shard, int num_shards) {
  std::vector<std::pair<int, int>> units;
  for (int p = 0; p < settings; ++p) {
    for (int n = 0; n < trials; ++n) {
      const long long u = static_cast<long long>(p) * trials + n;
      if (u % num_shards == shard) units.emplace_back(p, n);
    }
  }
  return units;
}

bool EmptyOrMissing(const std::string& dir) {
  std::error_code ec;
  return !fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec));
}

/// Creates `dir` holding only manifest.json, atomically (a staging sibling renamed into place).
void CreateSweepFolder(const std::string& dir, const std::string& manifest_json,
                       const std::string& option) {
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(dir), ec).lexically_normal();
  fs::create_directories(target.parent_path(), ec);
  const fs::path staging = target.parent_path() / ("." + target.filename().string() + ".partial-" +
                                                   std::to_string(static_cast<long>(getpid())));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec || access(staging.c_str(), W_OK) != 0) {
    throw InvalidInput("--" + option + ": cannot create '" + staging.string() + "'");
  }
  try {
    fs::create_directory(staging / "state");
    core::WriteFileAtomic(ManifestPath(staging.string()), manifest_json);
    if (fs::exists(target, ec)) fs::remove(target, ec);  // empty, checked by the caller
    fs::rename(staging, target);
  } catch (const std::exception& e) {
    fs::remove_all(staging, ec);
    throw core::IoError("cannot create '" + target.string() + "': " + e.what());
  }
}

void OpenSweepFolder(const std::string& dir, const Manifest& manifest, bool resume) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InvalidInput("--out: '" + dir + "' exists and is not a folder");
  }
  if (EmptyOrMissing(dir)) {
    CreateSweepFolder(dir, manifest.ToJson(), "out");
  } else if (!resume) {
    if (fs::exists(ManifestPath(dir), ec)) {
      throw InvalidInput("--out: '" + dir + "' holds another sweep (add --resume to continue it)");
    }
    throw InvalidInput("--out: '" + dir + "' exists and is not empty");
  } else {
    if (!fs::exists(ManifestPath(dir), ec)) {
      throw InvalidInput("--resume: '" + dir + "' is not a sweep folder (no manifest.json)");
    }
    const Manifest there = Manifest::FromJson(core::ReadFile(ManifestPath(dir)), ManifestPath(dir));
    std::string diff = ConfigurationDifference(there.configuration, manifest.configuration);
    if (diff.empty() &&
        (there.shard != manifest.shard || there.num_shards != manifest.num_shards)) {
      diff = "--shard/--num-shards are " + std::to_string(there.shard) + "/" +
             std::to_string(there.num_shards) + " there, " + std::to_string(manifest.shard) + "/" +
             std::to_string(manifest.num_shards) + " here";
    }
    if (!diff.empty()) {
      throw InvalidInput("--resume: '" + dir + "' was written with another configuration: " + diff);
    }
    if (there.program_version != manifest.program_version ||
        there.git_commit != manifest.git_commit) {
      // Not refused (a rebuilt binary of the same code is common), but results may then differ.
      std::fprintf(stderr,
                   "viomc sweep: warning: %s was started by viomc %s (commit %s), this is %s "
                   "(commit %s); byte identity holds only for the same code\n",
                   dir.c_str(), there.program_version.c_str(), there.git_commit.c_str(),
                   manifest.program_version.c_str(), manifest.git_commit.c_str());
    }
    RemoveStaleTemporaries(dir);
    fs::create_directories(dir + "/state", ec);
  }
}

}  // namespace viomc::experiments
