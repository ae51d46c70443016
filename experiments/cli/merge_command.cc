/// `viomc merge`: shard folders of one sweep into the folder an unsharded run writes.
#include <iostream>

#include "experiments/cli/command_line.h"
#include "experiments/merge.h"

namespace viomc::experiments {

int RunMergeCommand(const std::vector<std::string>& args) {
  std::string out_dir;
  std::vector<std::string> shards;
  po::options_description desc("viomc merge");
  auto add = desc.add_options();
  add("out", po::value(&out_dir), "the merged sweep folder to create");
  add("shards", po::value(&shards)->multitoken(), "the shard folders (also given positionally)");
  po::positional_options_description positional;
  positional.add("shards", -1);
  po::variables_map vm;
  if (!ParseCommandLine(args, "usage: viomc merge --out DIR SHARD_DIR...", desc, &vm,
                        &positional)) {
    return 0;
  }
  Require(!out_dir.empty(), "out", "is required");
  Require(!shards.empty(), "shards", "give the shard folders to merge");
  const MergeResult result = MergeShards(out_dir, shards);
  std::cout << result.BriefReport() << "written to " << out_dir << "\n";
  return 0;
}

}  // namespace viomc::experiments
