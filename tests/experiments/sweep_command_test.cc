/// `viomc sweep` and `viomc merge` end to end: bad input is one line and exit 2 with nothing
/// overwritten; SIGKILL at any moment then --resume, and Ctrl-C then --resume, end byte-identical
/// to an uninterrupted run; logs get one line per setting; merge of shards equals one run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "tests/experiments/run_viomc.h"
#include "tests/testing/files.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using testing::AllFiles;
using testing::DeterministicSweepFiles;
using testing::ReadText;
using testing::RunViomc;
using testing::Spawn;
using testing::TempPath;
using testing::Words;

const std::string kTiny = "sweep --preset tiny --estimators ekf --trials 4 --duration 2";

/// Waits until the folder has at least `n` setting checkpoints (or 60 s pass).
void WaitForCheckpoints(const std::string& dir, size_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    size_t count = 0;
    for (const auto& e : fs::directory_iterator(dir + "/state", ec)) {
      count += e.path().extension() == ".txt";
    }
    if (count >= n) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

TEST(SweepCommand, BadInputIsOneLineExitTwoAndNothingOverwritten) {
  const std::string out = TempPath("sweep_bad");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"sweep --preset papper --out " + out, "--preset: unknown preset 'papper' (valid: paper"},
      {"sweep --preset tiny --estimators ekf,kalman --out " + out,
       "--estimators: unknown estimator 'kalman' (valid: ekf"},
      {"sweep --preset tiny --trials 1 --out " + out,
       "--trials must be 0 or in [2, 1000000] (got 1)"},
      {"sweep --preset tiny --jobs 0 --out " + out, "--jobs must be in [1, 1024] (got 0)"},
      {"sweep --preset tiny --shard 2 --num-shards 2 --out " + out,
       "--shard must be in [0, num-shards - 1 = 1] (got 2)"},
      {"sweep --preset tiny --progress loud --out " + out,
       "--progress must be auto, bar, lines or quiet (got 'loud')"},
      {"sweep --preset tiny --assumed-sigma-scale 0 --out " + out,
       "--assumed-sigma-scale must be in (0, 1000] (got 0)"},
      {"sweep --preset tiny --sigma-px 1 --out " + out, "--sigma-px:"},
      {"sweep --preset tiny --variant k=kalman --out " + out,
       "--variant 'k=kalman': unknown back-end 'kalman' (valid: ekf"},
      {"sweep --preset tiny --estimators ekf,ekf-k --out " + out,
       "--estimators: unknown estimator 'ekf-k' (valid: ekf"},
      {"sweep --preset tiny --variant k=ekf:ekf.max-features=0 --out " + out,
       "--variant k: ekf.max-features must be in [1, 500] (got 0)"},
      {"sweep --preset tiny --variant k=ekf --variant k=swf --out " + out,
       "--variant: 'k' is defined twice"},
      {"sweep --preset tiny --variant ekf=swf --out " + out, "'ekf' is a back-end's own name"},
      {"sweep --preset tiny", "--out:"},
      {"sweep --out " + out, "--preset:"},
      {"merge --out " + out, "--shards:"},
  };
  for (const Case& c : cases) {
    const auto r = RunViomc(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }

  // A finished sweep: neither a new sweep nor a --resume with another configuration touches it.
  const std::string two = "sweep --preset tiny --estimators ekf --duration 2 --trials 2";
  ASSERT_EQ(RunViomc(two + " --out " + out).exit_code, 0);
  const auto before = AllFiles(out);
  const std::vector<Case> refused = {
      {two + " --out " + out, "holds another sweep (add --resume"},
      {"sweep --preset tiny --estimators ekf --trials 2 --duration 3 --resume --out " + out,
       "--duration is 2 there, 3 here"},
      {"sweep --preset tiny --estimators ekf --duration 2 --trials 3 --resume --out " + out,
       "--trials is 2 there, 3 here"},
      {two + " --world-seed 4 --resume --out " + out, "--world-seed is 0 there"},
      {two + " --ekf.max-features 30 --resume --out " + out,
       "--ekf.max-features is 60 there, 30 here"},
      {"merge --out " + out + " " + out, "exists and is not empty"},
  };
  for (const Case& c : refused) {
    const auto r = RunViomc(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_TRUE(before == AllFiles(out));
}

TEST(SweepCommand, JobsShardsAndMergeGiveByteIdenticalFiles) {
  const std::string one = TempPath("sweep_jobs1"), two = TempPath("sweep_jobs2");
  const auto r1 = RunViomc(kTiny + " --jobs 1 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  // In a log (not a terminal): one line per finished setting, no bar.
  EXPECT_EQ(std::count(r1.err.begin(), r1.err.end(), '\n'), 3) << r1.err;
  EXPECT_NE(r1.err.find("setting tiny-noise-p1 done: 4/12 trials"), std::string::npos) << r1.err;
  EXPECT_EQ(r1.err.find('\r'), std::string::npos);
  ASSERT_EQ(RunViomc(kTiny + " --jobs 2 --out " + two).exit_code, 0);
  EXPECT_TRUE(DeterministicSweepFiles(one) == DeterministicSweepFiles(two));

  std::string shards;
  std::vector<std::string> dirs;
  for (int s = 0; s < 4; ++s) {
    dirs.push_back(TempPath("sweep_shard" + std::to_string(s)));
    const std::string& dir = dirs.back();
    const auto r =
        RunViomc(kTiny + " --jobs 2 --shard " + std::to_string(s) + " --num-shards 4 --out " + dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (s != 2) shards += " " + dir;
  }
  const std::string merged = TempPath("sweep_merged");
  const auto missing = RunViomc("merge --out " + merged + shards);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("missing shard(s) 2 of 4"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(merged));
  const auto r = RunViomc("merge --out " + merged + shards + " " + dirs[2]);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(DeterministicSweepFiles(one) == DeterministicSweepFiles(merged));
}

TEST(SweepCommand, KilledAtAnyMomentThenResumedIsByteIdentical) {
  const std::string reference = TempPath("sweep_reference");
  ASSERT_EQ(RunViomc(kTiny + " --jobs 2 --out " + reference).exit_code, 0);
  // Kill after the first checkpoints exist and at a few later moments, then resume (once more
  // killed mid-resume for the middle case).
  for (int moment = 0; moment < 3; ++moment) {
    const std::string dir = TempPath("sweep_killed" + std::to_string(moment));
    std::vector<std::string> args =
        Words(kTiny + " --jobs 2 --checkpoint-interval 0.05 --out " + dir);
    const pid_t pid = Spawn(args, TempPath("killed_err.txt"));
    WaitForCheckpoints(dir, 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(150 * moment));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    args.push_back("--resume");
    if (moment == 1) {
      const pid_t again = Spawn(args, TempPath("killed_err.txt"));
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      kill(again, SIGKILL);
      waitpid(again, &status, 0);
    }
    const auto r = RunViomc(kTiny + " --jobs 2 --checkpoint-interval 0.05 --resume --out " + dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(DeterministicSweepFiles(reference) == DeterministicSweepFiles(dir))
        << "killed at moment " << moment;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
    }
  }
}

TEST(SweepCommand, CtrlCStopsAfterTheTrialsInFlightAndSaysHowToResume) {
  const std::string reference = TempPath("sweep_reference_int");
  ASSERT_EQ(RunViomc(kTiny + " --out " + reference).exit_code, 0);
  const std::string dir = TempPath("sweep_interrupted");
  const std::string err_file = TempPath("interrupted_err.txt");
  const pid_t pid = Spawn(Words(kTiny + " --jobs 2 --out " + dir), err_file);
  WaitForCheckpoints(dir, 1);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string err = ReadText(err_file);
  EXPECT_NE(err.find("resume with: viomc sweep"), std::string::npos) << err;
  EXPECT_NE(err.find(" --resume"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(dir + "/trials.csv"));  // what finished is written out
  EXPECT_FALSE(fs::exists(dir + "/summary.csv"));
  const auto r = RunViomc(kTiny + " --jobs 2 --resume --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(DeterministicSweepFiles(reference) == DeterministicSweepFiles(dir));
}

}  // namespace
}  // namespace viomc::experiments

namespace viomc::experiments {
namespace {

TEST(SweepCommand, BoundWritesOneRowPerWhiteNoiseSetting) {
  // tiny: 8 settings, of which white noise only at 1 px (once plain, once inflated): one row.
  const std::string out = TempPath("bound-sweep");
  const auto r = RunViomc(kTiny + " --bound --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadText(out + "/bound.csv");
  std::istringstream lines(csv);
  std::string header, row, extra;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_EQ(header.rfind("setting,sigma_px,rms_position_smoothing_m", 0), 0u) << header;
  EXPECT_EQ(row.rfind("tiny-noise-p1,1,", 0), 0u) << row;
  EXPECT_FALSE(std::getline(lines, extra)) << extra;
}

}  // namespace
}  // namespace viomc::experiments
