/// End-to-end tests of the `viomc` program's simulate and excitation commands.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/experiments/run_viomc.h"
#include "tests/testing/files.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::RunViomc;
using testing::TempPath;

TEST(Cli, BadInputIsOneLineExitTwoAndNoFolder) {
  const std::string out = TempPath("bad");
  const std::vector<std::string> cases = {
      "frobnicate",
      "simulate --out " + out + " --no-such-option 1",
      "simulate --out " + out + " --duration=-5",
      "simulate --out " + out + " --sigma-px=-1",
      "simulate --out " + out + " --drift-px=-0.1",
      "simulate --out " + out + " --attribution 1.5",
      "simulate --out " + out + " --world-seed abc",
      "simulate --out " + out + " --world-seed=-3",
      "simulate --out " + out + " --seed 1.5",
      "simulate --out /etc/hostname/sub",
      "simulate",
      "excitation --scenario " + out + "/missing",
  };
  for (const std::string& args : cases) {
    const auto r = RunViomc(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // The message names what is wrong.
  EXPECT_NE(RunViomc("simulate --out " + out + " --attribution 1.5").err.find("--attribution"),
            std::string::npos);
  EXPECT_NE(RunViomc("simulate --out " + out + " --world-seed abc").err.find("--world-seed"),
            std::string::npos);
  EXPECT_NE(RunViomc("frobnicate").err.find("simulate"), std::string::npos);  // lists valid ones
}

TEST(Cli, RunRejectsBadEstimatorOptions) {
  const std::string out = TempPath("run_bad");
  for (const std::string& args :
       {"run --out " + out + " --estimator nope", "run --out " + out + " --ekf.max-features 0",
        "run --out " + out + " --sigma-px=-1", "run --out " + out + " --assumed-sigma-px 0",
        "run --out " + out + " --ekf.gate-probability 2", "run --out " + out + " --seed x",
        // A prior std whose square overflows to inf (1e155^2 > 1.8e308): P0 is no covariance.
        "run --out " + out + " --prior-velocity-std 1e155",
        "run --out " + out + " --prior-rotation-std 1e300"}) {
    const auto r = RunViomc(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const auto r = RunViomc("run --out " + out + " --estimator nope");
  EXPECT_NE(r.err.find("valid: ekf"), std::string::npos) << r.err;
  EXPECT_NE(RunViomc("run --out " + out + " --ekf.max-features 0").err.find("--ekf.max-features"),
            std::string::npos);
  EXPECT_NE(RunViomc("run --out " + out + " --prior-velocity-std 1e155")
                .err.find("--prior-velocity-std"),
            std::string::npos);
}

TEST(Cli, RunWritesTrajectoryStatesAndMetrics) {
  const std::string out = TempPath("run_ok");
  const auto r = RunViomc("run --out " + out + " --duration 4 --sigma-px 1 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(ReadText(fs::path(out) / "metrics.json"));
  for (const char* key :
       {"ate_se3_rmse", "ate_posyaw_rmse", "rpe_trans_rmse", "rpe_rot_rmse_deg", "scale_factor",
        "nees_pose_mean", "diverged", "diverged_reason", "features_in_state_mean",
        "gating_rejections", "wall_time_s", "wall_time_per_frame_ms"}) {
    EXPECT_TRUE(metrics.contains(key)) << key;
  }
  EXPECT_EQ(metrics["diverged"], false);
  // One TUM line and one states.csv row per frame (4 s at 25 Hz, frame 0 included), and 15 + 120
  // covariance columns after the 17 state columns.
  const std::string tum = ReadText(fs::path(out) / "estimate.tum");
  EXPECT_EQ(std::count(tum.begin(), tum.end(), '\n'), 101);
  const std::string states = ReadText(fs::path(out) / "states.csv");
  EXPECT_EQ(std::count(states.begin(), states.end(), '\n'), 102);
  const std::string header = states.substr(0, states.find('\n'));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 16 + 120);
}

// `viomc run --seed S --setting K --trial I` is trial I of setting K of a sweep with master seed S:
// the same key, so the same start draw and noise, so the same numbers to the last bit (both files
// print doubles round-trip exactly). Two trials of the setting must also differ from each other,
// so a run that ignored --trial (the key (S, 0, 0) of before) cannot pass.
TEST(Cli, RunReproducesOneTrialOfASweep) {
  const std::string sweep = TempPath("run_sweep_trial");
  const auto s = RunViomc("sweep --preset tiny --estimators ekf --trials 3 --duration 2 --seed 5 "
                          "--progress quiet --out " + sweep);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  // Row of (setting 100 = tiny-noise-p1, trial I): ate_se3_rmse and nees_pose_mean as written.
  std::istringstream rows(ReadText(fs::path(sweep) / "trials.csv"));
  std::string line;
  std::getline(rows, line);
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    for (std::string f; std::getline(h, f, ',');) header.push_back(f);
  }
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::map<std::string, std::vector<std::string>> by_trial;
  while (std::getline(rows, line)) {
    std::vector<std::string> f;
    std::istringstream r(line);
    for (std::string x; std::getline(r, x, ',');) f.push_back(x);
    if (f[column("setting")] == "100") by_trial[f[column("trial")]] = f;
  }
  ASSERT_EQ(by_trial.size(), 3u);
  std::vector<double> ate;
  for (const char* trial : {"1", "2"}) {
    const std::string out = TempPath(std::string("run_trial_") + trial);
    const auto r = RunViomc("run --duration 2 --sigma-px 1 --assumed-sigma-px 1 --seed 5 "
                            "--setting 100 --trial " + std::string(trial) + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto metrics = nlohmann::json::parse(ReadText(fs::path(out) / "metrics.json"));
    const std::vector<std::string>& row = by_trial[trial];
    EXPECT_EQ(metrics["ate_se3_rmse"].get<double>(), std::stod(row[column("ate_se3_rmse")]));
    EXPECT_EQ(metrics["nees_pose_mean"].get<double>(), std::stod(row[column("nees_pose_mean")]));
    ate.push_back(metrics["ate_se3_rmse"].get<double>());
  }
  EXPECT_NE(ate[0], ate[1]);
}

// A variant defined in an INI file (one `variant =` line each) runs its base with the overrides:
// the same trajectory as the base given the same option on the command line.
TEST(Cli, RunTakesAVariantFromTheConfigFile) {
  const std::string ini = TempPath("variants.ini");
  std::ofstream(ini) << "variant = ekf-f30=ekf:ekf.max-features=30\n"
                        "variant = ekf-f20=ekf:ekf.max-features=20\n";
  const std::string a = TempPath("run_variant"), b = TempPath("run_variant_base");
  const std::string common = " --duration 2 --sigma-px 1 --seed 5 --out ";
  const auto r = RunViomc("run --config " + ini + " --estimator ekf-f20" + common + a);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("ekf-f20 on world 0", 0), 0u) << r.out;
  ASSERT_EQ(RunViomc("run --estimator ekf --ekf.max-features 20" + common + b).exit_code, 0);
  EXPECT_EQ(ReadText(fs::path(a) / "estimate.tum"), ReadText(fs::path(b) / "estimate.tum"));
  const std::string c = TempPath("run_variant_unknown");
  const auto unknown = RunViomc("run --config " + ini + " --estimator ekf-f9" + common + c);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--estimator: unknown estimator 'ekf-f9' (valid: ekf, "),
            std::string::npos)
      << unknown.err;
  EXPECT_NE(unknown.err.find(", ekf-f30, ekf-f20)"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(c));
}

TEST(Cli, HelpExitsZero) {
  for (const char* args : {"--help", "simulate --help", "excitation --help"}) {
    const auto r = RunViomc(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << args;
  }
}

TEST(Cli, SimulateIsByteIdenticalForASeedAndDiffersAcrossSeeds) {
  const std::string a = TempPath("sim_a"), b = TempPath("sim_b"), c = TempPath("sim_c");
  const std::string common = " --duration 3 --sigma-px 0.5 --drift-px 0.05 --attribution 0.1";
  ASSERT_EQ(RunViomc("simulate --out " + a + " --world-seed 4 --seed 2" + common).exit_code, 0);
  ASSERT_EQ(RunViomc("simulate --out " + b + " --world-seed 4 --seed 2" + common).exit_code, 0);
  ASSERT_EQ(RunViomc("simulate --out " + c + " --world-seed 5 --seed 2" + common).exit_code, 0);
  for (const char* file : {"groundtruth.tum", "groundtruth.csv", "imu.csv", "tracks.csv",
                           "points.csv", "camera.yaml", "imu.yaml", "excitation.json"}) {
    ASSERT_TRUE(fs::exists(fs::path(a) / file)) << file;
    EXPECT_EQ(ReadText(fs::path(a) / file), ReadText(fs::path(b) / file)) << file;
  }
  EXPECT_NE(ReadText(fs::path(a) / "groundtruth.csv"), ReadText(fs::path(c) / "groundtruth.csv"));
  EXPECT_NE(ReadText(fs::path(a) / "points.csv"), ReadText(fs::path(c) / "points.csv"));
  // Nothing but the scenario is left beside it (no staging folders).
  for (const auto& entry : fs::directory_iterator(fs::path(a).parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos);
  }
  // A second run into the same, now full, folder is refused and leaves it untouched.
  const std::string before = ReadText(fs::path(a) / "imu.csv");
  EXPECT_EQ(RunViomc("simulate --out " + a).exit_code, 2);
  EXPECT_EQ(ReadText(fs::path(a) / "imu.csv"), before);
  // The excitation command reads any scenario folder and agrees with excitation.json up to the
  // rounding of the attitude through the file's quaternions (~1e-16 rad, amplified by the finite
  // differences' 1/dt^2 = 1.6e5 into ~1e-10 relative at most).
  const auto r = RunViomc("excitation --scenario " + a + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto from_file = nlohmann::json::parse(r.out);
  const auto written = nlohmann::json::parse(ReadText(fs::path(a) / "excitation.json"));
  ASSERT_EQ(from_file["signals"].size(), 4u);
  for (const auto& [name, signal] : written["signals"].items()) {
    const double w = signal["whole"], f = from_file["signals"][name]["whole"];
    EXPECT_NEAR(f, w, 1e-8 * w) << name;
  }
}

TEST(Cli, ConfigFileSuppliesOptions) {
  const std::string dir = TempPath("config");
  const std::string ini = TempPath("config.ini");
  std::ofstream(ini) << "duration = 1\nworld-seed = 3\n";
  const auto r = RunViomc("simulate --out " + dir + " --config " + ini);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1.000 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("world seed 3"), std::string::npos) << r.out;
  std::ofstream(ini) << "duration = 1\nbogus = 3\n";
  EXPECT_EQ(RunViomc("simulate --out " + TempPath("config2") + " --config " + ini).exit_code, 2);
}

TEST(Cli, EstimatorOptionsComeFromTheirSectionOfTheConfigFile) {
  const std::string ini = TempPath("estimators.ini");
  const std::string out = TempPath("estimators_ini");
  // Section [swf] reaches --swf.loss; a name that is not an enumerator is refused by name.
  std::ofstream(ini) << "[swf]\nwindow-size = 5\nloss = l1\n";
  auto r = RunViomc("run --estimator swf --duration 1 --out " + out + " --config " + ini);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "viomc run: --swf.loss must be huber, cauchy or none (got 'l1')\n");
  std::ofstream(ini) << "[ekf]\nmax-features = 0\n";
  r = RunViomc("run --duration 1 --out " + out + " --config " + ini);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "viomc run: --ekf.max-features must be in [1, 500] (got 0)\n");
  r = RunViomc("run --estimator swf --duration 1 --out " + out + " --swf.linear-solver cg");
  EXPECT_EQ(r.err,
            "viomc run: --swf.linear-solver must be dense-schur or sparse-schur (got 'cg')\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, HelpShowsDefaultsAsWrittenAndEnumNames) {
  for (const char* command : {"simulate", "run", "sweep"}) {
    const auto r = RunViomc(std::string(command) + " --help");
    ASSERT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find("--sigma-alpha arg (=0.1) "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--gyroscope-random-walk arg (=5e-06) "), std::string::npos) << r.out;
    // No default printed with the 17 digits of a binary double.
    EXPECT_EQ(r.out.find("00000000"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("99999999"), std::string::npos) << r.out;
  }
  const std::string help = RunViomc("run --help").out;
  for (const char* expected :
       {"--ekf.min-depth arg (=0.1) ", "--swf.function-tolerance arg (=1e-06) ",
        "--swf.marginalize arg (=true) ", "--swf.loss arg (=huber) ", "huber, cauchy or none",
        "--swf.linear-solver arg (=dense-schur)", "dense-schur or sparse-schur",
        "EKF (--ekf.NAME or [ekf] in --config)"}) {
    EXPECT_NE(help.find(expected), std::string::npos) << expected << "\n" << help;
  }
  // Every estimator the factory knows has its section of options.
  const std::string err = RunViomc("run --estimator nope --out " + TempPath("nope")).err;
  const size_t valid = err.find("(valid: ");
  ASSERT_NE(valid, std::string::npos) << err;
  std::stringstream names(err.substr(valid + 8, err.find(')', valid) - valid - 8));
  int sections = 0;
  for (std::string name; std::getline(names >> std::ws, name, ',');) {
    EXPECT_NE(help.find("(--" + name + ".NAME or [" + name + "] in --config)"), std::string::npos)
        << name;
    ++sections;
  }
  EXPECT_GE(sections, 2);
}

TEST(Cli, SimulateFliesAPoseFile) {
  // A 6 s figure-eight at 50 Hz in EuRoC's layout: knots every 20 ms, the spline from 20 ms to
  // 5.98 s; --time-offset 1 --keep-duration 4 keeps 4 s, ticks 0..1600.
  const std::string dir = TempPath("traj"), csv = dir + "_poses.csv", out = dir + "_out";
  std::ostringstream text;
  text << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
          "q_RS_z []\n";
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.02 * k, w = 2.0 * M_PI / 6.0;
    const double yaw = 0.4 * std::sin(w * t);
    text << 1000000000LL + 20000000LL * k << "," << 2.0 * std::sin(w * t) << ","
         << std::sin(2 * w * t) << ",0.5," << std::cos(yaw / 2) << ",0,0," << std::sin(yaw / 2)
         << "\n";
  }
  std::ofstream(csv) << text.str();
  const auto ok = RunViomc("simulate --trajectory " + csv + " --time-offset 1 --keep-duration 4 "
                           "--cloud-margin 3 --out " + out);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("trajectory from " + csv), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("4.000 s"), std::string::npos) << ok.out;
  const std::string tum = ReadText(fs::path(out) / "groundtruth.tum");
  EXPECT_EQ(std::count(tum.begin(), tum.end(), '\n'), 1601);
  // The points fill the path's box grown by 3 m: |x| <= 2 + 3, |y| <= 1 + 3, z in [-2.5, 3.5].
  std::istringstream points(ReadText(fs::path(out) / "points.csv"));
  std::string line;
  std::getline(points, line);  // header
  int count = 0;
  while (std::getline(points, line)) {
    double id, x, y, z;
    char c;
    std::istringstream(line) >> id >> c >> x >> c >> y >> c >> z;
    EXPECT_LE(std::abs(x), 5.0 + 1e-9) << line;
    EXPECT_LE(std::abs(y), 4.0 + 1e-9) << line;
    EXPECT_TRUE(z >= -2.5 - 1e-9 && z <= 3.5 + 1e-9) << line;
    ++count;
  }
  EXPECT_EQ(count, 1000);
  // Bad input: one line naming file:line or the option, exit 2, no folder.
  std::ofstream(dir + "_bad.tum") << "0 0 0 0 0 0 0 1\n0.1 0 0 zero 0 0 0 1\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--trajectory " + dir + "_bad.tum", dir + "_bad.tum:2: tz 'zero'"},
      {"--trajectory " + csv + " --duration 10", "--duration:"},
      {"--trajectory " + csv + " --time-offset 6", csv + ": the trajectory leaves fewer"},
      {"--trajectory " + csv + " --knot-spacing=-1", "--knot-spacing"},
      {"--trajectory " + csv + " --trajectory-format kitti", "--trajectory-format"},
  };
  for (const auto& [args, needle] : bad) {
    const auto b = RunViomc("simulate " + args + " --out " + dir + "_none");
    EXPECT_EQ(b.exit_code, 2) << args;
    EXPECT_NE(b.err.find(needle), std::string::npos) << args << "\n" << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
    EXPECT_FALSE(fs::exists(dir + "_none")) << args;
  }
}

}  // namespace
}  // namespace viomc::experiments
