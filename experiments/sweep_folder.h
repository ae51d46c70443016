/// A sweep folder's life: created atomically with its manifest, checked before a --resume, and
/// the (setting, trial) units each shard holds (docs/design.md section 10).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "experiments/manifest.h"

namespace viomc::experiments {

/// The units of shard `shard` of `num_shards` in canonical order, as (position, trial): unit
/// u = position * trials + trial belongs to shard u mod num_shards.
std::vector<std::pair<int, int>> ShardUnits(int settings, int trials, int shard, int num_shards);

/// True when `dir` does not exist or is an empty folder.
bool EmptyOrMissing(const std::string& dir);

/// Creates `dir` holding only manifest.json and state/, atomically (a staging sibling renamed
/// into place); `dir` must be empty or missing. Throws core::InvalidInput naming --`option` when
/// the staging folder cannot be made.
void CreateSweepFolder(const std::string& dir, const std::string& manifest_json,
                       const std::string& option);

/// Makes `dir` ready for the sweep of `manifest`: creates it when empty or missing; else, with
/// `resume`, checks that it holds a sweep of the same configuration and shard (warning on stderr
/// when another program version wrote it) and removes stale temporaries. Throws
/// core::InvalidInput naming --out or --resume otherwise; nothing there is touched then.
void OpenSweepFolder(const std::string& dir, const Manifest& manifest, bool resume);

}  // namespace viomc::experiments
