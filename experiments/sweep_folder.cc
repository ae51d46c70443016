#include "experiments/sweep_folder.h"

#include <unistd.h>

#include <atomic>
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

std::string SweepLockPath(const std::string& dir) { return dir + "/.lock"; }

core::FolderLock LockSweepFolder(const std::string& dir, const std::string& option, bool shared) {
  core::FolderLock lock;
  std::error_code ec;
  // Every writer creates the lock file first, so a reader finding none has nothing to wait for
  // (and must not write into a folder it only reads).
  if (shared && !fs::exists(SweepLockPath(dir), ec)) return lock;
  switch (lock.Lock(SweepLockPath(dir), shared)) {
    case core::FolderLock::Result::kLocked:
      break;
    case core::FolderLock::Result::kHeld:
      throw InvalidInput("--" + option + ": '" + dir +
                         "' is in use by another viomc process (it holds " + SweepLockPath(dir) +
                         "); wait for it to end");
    case core::FolderLock::Result::kUnsupported:
      static std::atomic<bool> warned{false};
      if (!warned.exchange(true)) {
        std::fprintf(stderr,
                     "viomc: warning: cannot lock %s; make sure no other process writes this "
                     "sweep folder meanwhile\n",
                     SweepLockPath(dir).c_str());
      }
      break;
  }
  return lock;
}

core::FolderLock CreateSweepFolder(const std::string& dir, const std::string& manifest_json,
                                   const std::string& option) {
  std::error_code ec;
  const std::string target = core::NormalFolderPath(dir);
  if (target.empty()) throw InvalidInput("--" + option + ": '" + dir + "' names no folder");
  const std::string created_parents = core::CreateParents(target);
  core::RemoveStaleStaging(target);
  const fs::path staging = core::StagingPath(target);
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec || access(staging.c_str(), W_OK) != 0) {
    core::RemoveCreatedParents(target, created_parents);
    throw InvalidInput("--" + option + ": cannot create '" + staging.string() + "'");
  }
  core::FolderLock staging_lock;
  staging_lock.Lock(staging.string());  // tells RemoveStaleStaging of others it is in use
  try {
    core::FolderLock lock = LockSweepFolder(staging.string(), option, false);
    fs::create_directory(staging / "state");
    core::WriteFileAtomic(ManifestPath(staging.string()), manifest_json);
    if (fs::exists(target, ec)) fs::remove(target, ec);  // empty, checked by the caller
    fs::rename(staging, target, ec);                     // the lock moves with its file
    if (ec && !EmptyOrMissing(target)) {
      // Another sweep found the folder missing too and created it first: that one runs.
      throw InvalidInput("--" + option + ": '" + dir +
                         "' is in use by another viomc process (it created the folder "
                         "meanwhile); wait for it to end, then --resume it if it stopped");
    }
    if (ec) throw fs::filesystem_error("cannot rename", staging, target, ec);
    return lock;
  } catch (const InvalidInput&) {
    fs::remove_all(staging, ec);
    core::RemoveCreatedParents(target, created_parents);  // only those left empty
    throw;
  } catch (const std::exception& e) {
    fs::remove_all(staging, ec);
    core::RemoveCreatedParents(target, created_parents);
    throw core::IoError("cannot create '" + target + "': " + e.what());
  }
}

core::FolderLock OpenSweepFolder(const std::string& dir, const Manifest& manifest, bool resume) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InvalidInput("--out: '" + dir + "' exists and is not a folder");
  }
  if (EmptyOrMissing(dir)) return CreateSweepFolder(dir, manifest.ToJson(), "out");
  if (!resume) {
    if (fs::exists(ManifestPath(dir), ec)) {
      throw InvalidInput("--out: '" + dir + "' holds another sweep (add --resume to continue it)");
    }
    throw InvalidInput("--out: '" + dir + "' exists and is not empty");
  } else {
    if (!fs::exists(ManifestPath(dir), ec)) {
      throw InvalidInput("--resume: '" + dir + "' is not a sweep folder (no manifest.json)");
    }
    core::FolderLock lock = LockSweepFolder(dir, "resume", false);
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
    core::RemoveStaleStaging(core::NormalFolderPath(dir));
    fs::create_directories(dir + "/state", ec);
    return lock;
  }
}

}  // namespace viomc::experiments
