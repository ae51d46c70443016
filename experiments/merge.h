/// Merging the complete shard folders of one sweep into the folder an unsharded run writes
/// (docs/design.md section 10).
#pragma once

#include <string>
#include <vector>

#include "experiments/result_files.h"

namespace viomc::experiments {

/// What a merge did.
struct MergeResult {
  int shards = 0;
  int units = 0;
  std::vector<SettingSummary> summaries;
  std::vector<EstimatorTiming> timings;  ///< per estimator, over every merged trial

  /// A few lines for a terminal.
  std::string BriefReport() const;
};

/// Combines complete shard folders of one sweep into `out_dir` (created; must not exist or be
/// empty), giving the files one unsharded run writes. Throws core::InvalidInput when the shards
/// differ in configuration, overlap, or miss trials (naming the missing shards).
MergeResult MergeShards(const std::string& out_dir, const std::vector<std::string>& shard_dirs);

}  // namespace viomc::experiments
