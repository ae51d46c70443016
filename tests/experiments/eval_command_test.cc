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

TEST_F(EvalCommandTest, EurocGroundTruthIsDetectedAndGivesTheTumNumbers) {
  // gt.csv: the poses of gt.tum in EuRoC's layout (ns stamps, quaternion w first, 17 columns).
  std::string csv = "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], ...\n";
  std::string estimate;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.04 * k;
    csv += std::to_string(40000000LL * k) + "," + std::to_string(std::cos(t)) + "," +
           std::to_string(std::sin(t)) + ",0.1,1,0,0,0,0,0,0,0,0,0,0,0,0\n";
    estimate += std::to_string(t) + " " + std::to_string(std::cos(t) + 0.01 * std::sin(7 * t)) +
                " " + std::to_string(std::sin(t)) + " 0.1 0 0 0 1\n";
  }
  Write("gt.csv", csv);
  Write("est.tum", estimate);
  const std::string rest = " --estimate " + Path("est.tum") + " --json";
  const EvalRun tum = Eval("--groundtruth " + Path("gt.tum") + rest);
  const EvalRun euroc = Eval("--groundtruth " + Path("gt.csv") + rest);
  const EvalRun forced = Eval("--groundtruth " + Path("gt.csv") + rest + " --format euroc");
  ASSERT_EQ(tum.exit_code, 0) << tum.err;
  ASSERT_EQ(euroc.exit_code, 0) << euroc.err;
  const nlohmann::json a = nlohmann::json::parse(tum.out), b = nlohmann::json::parse(euroc.out);
  EXPECT_EQ(b["matched"], 100);
  EXPECT_EQ(a["pairs"], b["pairs"]);
  // Same positions; the stamps differ only in the last bits (ns / 1e9 against the decimal text).
  for (const char* key : {"ate_rmse", "ate_max", "rpe_trans_rmse", "rpe_rot_rmse_deg"}) {
    EXPECT_NEAR(a[key].get<double>(), b[key].get<double>(), 1e-12) << key;
  }
  EXPECT_GT(a["ate_rmse"].get<double>(), 1e-3);  // the comparison is not of zeros
  // --format euroc on both files: the TUM estimate is refused at its first line.
  EXPECT_EQ(forced.exit_code, 2);
  EXPECT_NE(forced.err.find(Path("est.tum") + ":1: expected at least 8 comma-separated"),
            std::string::npos)
      << forced.err;
  Write("bad.csv", "#timestamp,...\n0,1,2,3,1,0,0,0\n40000000,1,two,3,1,0,0,0\n");
  ExpectOneLineError("--groundtruth " + Path("bad.csv") + rest,
                     Path("bad.csv") + ":3: py 'two' is not a finite number");
  ExpectOneLineError("--groundtruth " + Path("gt.csv") + rest + " --format kitti",
                     "--format: unknown format 'kitti'");
}

TEST_F(EvalCommandTest, SpacedPairsAreEvosDefaultSelection) {
  // The estimate is gt.tum with pose 50 moved 0.3 m along z (rotations are the identity), no
  // alignment, d = 25 frames.
  //   spaced: ids 0, 25, 50, 75 -> pairs (0,25), (25,50), (50,75) with |T(E)| = 0, 0.3, 0.3:
  //           rmse sqrt(0.18 / 3), mean 0.2, median 0.3, max 0.3.
  //   all:    75 pairs (i, i + 25), two of them (25, 50) and (50, 75) at 0.3: mean 0.6 / 75.
  std::string estimate;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.04 * k;
    estimate += std::to_string(t) + " " + std::to_string(std::cos(t)) + " " +
                std::to_string(std::sin(t)) + (k == 50 ? " 0.4" : " 0.1") + " 0 0 0 1\n";
  }
  Write("moved.tum", estimate);
  const std::string args = "--groundtruth " + Path("gt.tum") + " --estimate " + Path("moved.tum") +
                           " --align none --delta 25 --delta-unit f --json";
  const EvalRun spaced = Eval(args + " --pairs spaced");
  const EvalRun all = Eval(args);
  ASSERT_EQ(spaced.exit_code, 0) << spaced.err;
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const nlohmann::json s = nlohmann::json::parse(spaced.out), a = nlohmann::json::parse(all.out);
  // The text's 6 decimals move the positions by up to 5e-7 m.
  const double tol = 2e-6;
  EXPECT_EQ(s["pairs"], 3);
  EXPECT_EQ(s["rpe_pairs"], "spaced");
  EXPECT_NEAR(s["rpe_trans_rmse"].get<double>(), std::sqrt(0.18 / 3.0), tol);
  EXPECT_NEAR(s["rpe_trans_mean"].get<double>(), 0.2, tol);
  EXPECT_NEAR(s["rpe_trans_median"].get<double>(), 0.3, tol);
  EXPECT_NEAR(s["rpe_trans_max"].get<double>(), 0.3, tol);
  EXPECT_EQ(a["pairs"], 75);
  EXPECT_EQ(a["rpe_pairs"], "all");
  EXPECT_NEAR(a["rpe_trans_mean"].get<double>(), 0.6 / 75.0, tol);
  EXPECT_NEAR(a["rpe_trans_max"].get<double>(), 0.3, tol);
  ExpectOneLineError(args + " --pairs consecutive", "--pairs: unknown pair selection");
}

}  // namespace
