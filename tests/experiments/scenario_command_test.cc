/// `viomc run|sweep --scenario DIR` end to end: on the folder `viomc simulate --noise-free` wrote,
/// a sweep (every corruption of the tiny preset) and a run give byte-identical results to the same
/// sweep and run on the simulated world; shards and resume work, a changed folder is refused on
/// resume; a folder without ground truth gives estimates without metrics; bad input is one line,
/// exit 2, nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/experiments/run_viomc.h"
#include "tests/testing/files.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using testing::DeterministicSweepFiles;
using testing::ReadText;
using testing::RunViomc;
using testing::TempPath;

/// The world of the comparisons: 2 s (frames 0..50, one on the last tick), world seed 3.
const std::string kWorld = "--world-seed 3 --duration 2";
const std::string kSweep = "sweep --preset tiny --estimators ekf,swf --trials 2";

/// The noise-free scenario folder of kWorld, written once per test binary run.
const std::string& Scenario() {
  static const std::string dir = [] {
    const std::string d = TempPath("scenario_world3");
    const auto r = RunViomc("simulate --noise-free " + kWorld + " --out " + d);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("noise-free IMU and tracks"), std::string::npos) << r.out;
    return d;
  }();
  return dir;
}

/// The text without its lines that hold a wall time (metrics.json's last two).
std::string WithoutWallTimes(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.find("wall_time") == std::string::npos) out += line + "\n";
  }
  return out;
}

/// DeterministicSweepFiles without manifest.json (which names the scenario).
std::map<std::string, std::string> Results(const std::string& dir) {
  auto files = DeterministicSweepFiles(dir);
  files.erase("manifest.json");
  return files;
}

TEST(ScenarioCommand, SweepOnTheFolderEqualsTheSweepOnItsWorld) {
  const std::string world = TempPath("scenario_sweep_world"), folder = TempPath("scenario_sweep");
  const auto a = RunViomc(kSweep + " " + kWorld + " --jobs 2 --out " + world);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = RunViomc(kSweep + " --scenario " + Scenario() + " --jobs 2 --out " + folder);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto expected = Results(world);
  ASSERT_FALSE(expected.at("summary.csv").empty());
  EXPECT_EQ(expected.size(), 2u + 3u * 2u);  // trials, summary, a stats file per setting, estimator
  EXPECT_TRUE(Results(folder) == expected);
  // Every row has its accuracy: the folder's ground truth was read.
  EXPECT_EQ(ReadText(folder + "/trials.csv").find(",,,"), std::string::npos);

  const auto manifest = nlohmann::json::parse(ReadText(folder + "/manifest.json"));
  EXPECT_EQ(manifest.at("scenario").get<std::string>(), fs::absolute(Scenario()).string());
  EXPECT_EQ(manifest.at("configuration").at("scenario-checksum").get<std::string>().size(), 16u);
  EXPECT_EQ(manifest.at("configuration").at("scenario-truth"), "groundtruth_exact.csv");
  // The folder fixes the world: no world seed is recorded for it (the simulated sweep has one).
  EXPECT_FALSE(manifest.contains("world_seed"));
  EXPECT_FALSE(manifest.at("configuration").contains("world-seed"));
  const auto world_manifest = nlohmann::json::parse(ReadText(world + "/manifest.json"));
  EXPECT_FALSE(world_manifest.contains("scenario"));
  EXPECT_EQ(world_manifest.at("world_seed"), 3);
  EXPECT_EQ(world_manifest.at("configuration").at("world-seed"), "3");

  // Shards of the scenario sweep merge into the same files.
  std::string shards;
  for (int s = 0; s < 2; ++s) {
    const std::string dir = TempPath("scenario_shard" + std::to_string(s));
    const auto r = RunViomc(kSweep + " --scenario " + Scenario() + " --shard " + std::to_string(s) +
                            " --num-shards 2 --out " + dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    shards += " " + dir;
  }
  const std::string merged = TempPath("scenario_merged");
  ASSERT_EQ(RunViomc("merge --out " + merged + shards).exit_code, 0);
  EXPECT_TRUE(DeterministicSweepFiles(merged) == DeterministicSweepFiles(folder));

  // Resume: the same folder continues; a changed one is refused, naming the checksum.
  const auto again = RunViomc(kSweep + " --scenario " + Scenario() + " --resume --out " + folder);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  const std::string changed = TempPath("scenario_changed");
  fs::copy(Scenario(), changed);
  std::ofstream(changed + "/imu.yaml", std::ios::app) << "# edited\n";
  const auto refused = RunViomc(kSweep + " --scenario " + changed + " --resume --out " + folder);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--scenario-checksum is "), std::string::npos) << refused.err;
  EXPECT_TRUE(Results(folder) == expected);
}

TEST(ScenarioCommand, RunOnTheFolderEqualsTheRunOnItsWorldAndNeedsNoTruth) {
  const std::string trial = " --sigma-px 1 --drift-px 0.05 --attribution 0.1 --seed 4";
  const std::string world = TempPath("scenario_run_world"), folder = TempPath("scenario_run");
  for (const std::string& estimator : {"ekf", "swf"}) {
    fs::remove_all(world);
    fs::remove_all(folder);
    const std::string run = "run --estimator " + estimator + trial;
    ASSERT_EQ(RunViomc(run + " " + kWorld + " --out " + world).exit_code, 0);
    const auto r = RunViomc(run + " --scenario " + Scenario() + " --out " + folder);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find(estimator + " on scenario "), std::string::npos) << r.out;
    for (const char* file : {"estimate.tum", "states.csv", "metrics.json"}) {
      const std::string text = ReadText(world + "/" + file);
      ASSERT_FALSE(text.empty()) << file;
      EXPECT_EQ(WithoutWallTimes(ReadText(folder + "/" + file)), WithoutWallTimes(text)) << file;
    }
  }

  // Without ground truth: start.csv (the state at t = 0) only. The Brownian world starts at
  // R = I, exact in a quaternion, so the estimates are the same; the metrics are empty.
  const std::string bare = TempPath("scenario_no_truth");
  fs::copy(Scenario(), bare);
  const std::string gt = ReadText(bare + "/groundtruth.csv");
  std::ofstream(bare + "/start.csv") << gt.substr(0, gt.find('\n', gt.find('\n') + 1) + 1);
  fs::remove(bare + "/groundtruth.csv");
  fs::remove(bare + "/groundtruth_exact.csv");
  const std::string out = TempPath("scenario_run_no_truth");
  const auto r = RunViomc("run --estimator swf" + trial + " --scenario " + bare + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no ground truth in " + bare), std::string::npos) << r.out;
  EXPECT_EQ(ReadText(out + "/estimate.tum"), ReadText(folder + "/estimate.tum"));
  const auto metrics = nlohmann::json::parse(ReadText(out + "/metrics.json"));
  EXPECT_TRUE(metrics.at("ate_se3_rmse").is_null());
  EXPECT_TRUE(metrics.at("nees_pose_mean").is_null());
  EXPECT_TRUE(metrics.at("final_position_error_m").is_null());
  EXPECT_EQ(metrics.at("frames"), 51);
  const std::string sweep = TempPath("scenario_sweep_no_truth");
  const auto s = RunViomc(kSweep + " --scenario " + bare + " --out " + sweep);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("no ground truth in " + bare), std::string::npos) << s.out;
  const auto manifest = nlohmann::json::parse(ReadText(sweep + "/manifest.json"));
  EXPECT_EQ(manifest.at("configuration").at("scenario-truth"), "none");
}

TEST(ScenarioCommand, BadInputIsOneLineExitTwoAndNothingWritten) {
  const std::string broken = TempPath("scenario_broken");
  fs::copy(Scenario(), broken);
  { std::ofstream(broken + "/tracks.csv", std::ios::app) << "2040000000,999999,1,1\n"; }
  const std::string out = TempPath("scenario_bad_out");
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"run --scenario " + broken, broken + "/tracks.csv:"},
      {kSweep + " --scenario " + broken, "is after the IMU's last tick"},
      {"run --scenario " + TempPath("scenario_nowhere"), "is not a folder"},
      {"run --world-seed 2 --scenario " + Scenario(), "--world-seed: describes the simulated"},
      {kSweep + " --duration 2 --scenario " + Scenario(), "--duration: describes the simulated"},
      {kSweep + " --num-points 10 --scenario " + Scenario(), "--num-points: describes"},
      {kSweep + " --bound --scenario " + Scenario(), "--bound: needs the simulated world"},
      {"simulate --noise-free --sigma-px 1", "--sigma-px: corrupts the tracks"},
  };
  for (const Case& c : cases) {
    const auto r = RunViomc(c.args + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace viomc::experiments
