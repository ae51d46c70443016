/// End-to-end checks of `viomc eval`: bad input gives one line on stderr and exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/testing/files.h"

#ifndef VIOMC_BINARY
#error "VIOMC_BINARY must name the viomc executable"
#endif

namespace {

namespace fs = std::filesystem;

struct EvalRun {
  int exit_code = -1;
  std::string out, err;
};

class EvalCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("viomc_eval_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    std::string good;
    for (int k = 0; k < 100; ++k) {
      // A planar circle, so every alignment is well posed.
      const double t = 0.04 * k;
      good += std::to_string(t) + " " + std::to_string(std::cos(t)) + " " +
              std::to_string(std::sin(t)) + " 0.1 0 0 0 1\n";
    }
    Write("gt.tum", good);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
  }
  /// Runs `viomc eval ARGS` (shell text).
  EvalRun Eval(const std::string& args) const {
    const std::string out = Path("out.txt"), err = Path("err.txt");
    const std::string command =
        std::string(VIOMC_BINARY) + " eval " + args + " > " + out + " 2> " + err + " < /dev/null";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, viomc::testing::ReadText(out),
            viomc::testing::ReadText(err)};
  }
  /// Expects exit status 2 and exactly one stderr line containing `needle`.
  void ExpectOneLineError(const std::string& args, const std::string& needle) const {
    const EvalRun r = Eval(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }

  fs::path dir_;
};

TEST_F(EvalCommandTest, GoodInputPrintsJsonWithEveryKey) {
  const EvalRun r =
      Eval("--groundtruth " + Path("gt.tum") + " --estimate " + Path("gt.tum") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"ate_rmse", "ate_mean", "ate_median", "ate_std", "ate_max",
                          "ate_rot_rmse_deg", "rpe_trans_rmse", "rpe_trans_mean",
                          "rpe_rot_rmse_deg", "scale_factor", "sim3_scale", "pairs", "matched"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["matched"], 100);
  EXPECT_EQ(j["pairs"], 75);  // 1 s at 25 Hz over 100 poses
  EXPECT_LT(j["ate_rmse"].get<double>(), 1e-12);
}

TEST_F(EvalCommandTest, MissingFile) {
  ExpectOneLineError("--groundtruth " + Path("gt.tum") + " --estimate " + Path("none.tum"),
                     Path("none.tum") + ": cannot read");
  ExpectOneLineError("--estimate " + Path("gt.tum"), "--groundtruth: is required");
}

TEST_F(EvalCommandTest, MalformedLinesNameFileAndLine) {
  Write("columns.tum", "# header\n0 1 2 3 0 0 0 1\n0.04 1 2 3 0 0 1\n");
  ExpectOneLineError("--groundtruth " + Path("gt.tum") + " --estimate " + Path("columns.tum"),
                     Path("columns.tum") + ":3: expected 8 columns");
  Write("word.tum", "0 1 2 x 0 0 0 1\n");
  ExpectOneLineError("--groundtruth " + Path("word.tum") + " --estimate " + Path("gt.tum"),
                     Path("word.tum") + ":1: tz 'x' is not a finite number");
  Write("nan.tum", "0 1 2 3 0 0 0 1\n0.04 nan 2 3 0 0 0 1\n");
  ExpectOneLineError("--groundtruth " + Path("gt.tum") + " --estimate " + Path("nan.tum"),
                     Path("nan.tum") + ":2: tx 'nan'");
  Write("inf.tum", "0 1 2 3 0 0 0 -inf\n");
  ExpectOneLineError("--groundtruth " + Path("gt.tum") + " --estimate " + Path("inf.tum"),
                     Path("inf.tum") + ":1: qw '-inf'");
  Write("back.tum", "0.08 1 2 3 0 0 0 1\n0.04 1 2 3 0 0 0 1\n");
  ExpectOneLineError("--groundtruth " + Path("gt.tum") + " --estimate " + Path("back.tum"),
                     Path("back.tum") + ":2: time stamp goes backwards");
}

TEST_F(EvalCommandTest, NoMatchingStamps) {
  Write("late.tum", "100 1 2 3 0 0 0 1\n100.04 1 2 3 0 0 0 1\n");
  ExpectOneLineError("--groundtruth " + Path("gt.tum") + " --estimate " + Path("late.tum"),
                     "no matching time stamps");
}

TEST_F(EvalCommandTest, BadOptions) {
  const std::string files = "--groundtruth " + Path("gt.tum") + " --estimate " + Path("gt.tum");
  ExpectOneLineError(files + " --align SE3", "--align: unknown alignment 'SE3'");
  ExpectOneLineError(files + " --delta-unit h", "--delta-unit: unknown unit 'h'");
  ExpectOneLineError(files + " --delta 0", "--delta:");
  ExpectOneLineError(files + " --delta 2.5 --delta-unit f", "--delta:");
  ExpectOneLineError(files + " --delta 100", "--delta: no RPE pair");
  ExpectOneLineError(files + " --max-diff -1", "--max-diff:");
  ExpectOneLineError(files + " --n-align 0", "--n-align:");
}

}  // namespace
