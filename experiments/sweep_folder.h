/// A sweep folder's life: created atomically with its manifest, checked before a --resume, and
/// the (setting, trial) units each shard holds (docs/design.md section 10).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/folders.h"
#include "experiments/manifest.h"

namespace viomc::experiments {

/// The units of shard `shard` of `num_shards` in canonical order, as (position, trial): unit
/// u = position * trials + trial belongs to shard u mod num_shards.
std::vector<std::pair<int, int>> ShardUnits(int settings, int trials, int shard, int num_shards);

/// True when `dir` does not exist or is an empty folder.
bool EmptyOrMissing(const std::string& dir);

/// The lock file of a sweep folder: a process that writes the folder holds it exclusively
/// (core::FolderLock), one that reads it whole (merge) shared.
std::string SweepLockPath(const std::string& dir);

/// Takes the lock of the sweep folder `dir` (shared or exclusive); throws core::InvalidInput
/// naming --`option` when another process holds it. Where the file system cannot lock, warns once
/// on stderr and goes on unprotected.
core::FolderLock LockSweepFolder(const std::string& dir, const std::string& option, bool shared);

/// Creates `dir` holding only manifest.json, state/ and the lock file, atomically (a staging
/// sibling renamed into place) and returns its exclusive lock; `dir` must be empty or missing.
/// Staging folders killed processes left for `dir` are removed first, and parents created for it
/// are removed again on failure. Throws core::InvalidInput naming --`option` when the staging
/// folder cannot be made, or when another process created `dir` meanwhile (two sweeps started
/// at once on a new folder: one runs, the other is refused).
core::FolderLock CreateSweepFolder(const std::string& dir, const std::string& manifest_json,
                                   const std::string& option);

/// Makes `dir` ready for the sweep of `manifest` and returns its exclusive lock, to hold while
/// the sweep writes: creates it when empty or missing; else, with `resume`, checks that no other
/// process has it open and that it holds a sweep of the same configuration and shard (warning on
/// stderr when another program version wrote it), and removes stale temporaries. Throws
/// core::InvalidInput naming --out or --resume otherwise; nothing there is touched then.
core::FolderLock OpenSweepFolder(const std::string& dir, const Manifest& manifest, bool resume);

}  // namespace viomc::experiments
