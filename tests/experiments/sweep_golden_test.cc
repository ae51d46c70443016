/// Regression test of the estimators through a small fixed-seed sweep: its summary is compared
/// with golden values committed in tests/experiments/golden/, within tolerances derived from the
/// Monte-Carlo spread rather than from what one run printed.
///
/// For a metric with per-trial standard deviation s over n trials, the mean of a sweep of the
/// same distribution differs from the golden mean by about N(0, s_g^2/n_g + s^2/n) if the
/// estimator's behavior is unchanged but its random outcomes moved (a reordered floating-point
/// sum, a different but equivalent algorithm). The check is
///   |mean - mean_g| <= z sqrt(s_g^2 / n_g + s^2 / n),   z = 5,
/// which with s estimated from 12 trials (Student t, 11 dof) fails a sound change with
/// probability ~4e-4 per metric, ~1 % over the 18 compared. Same code and seeds reproduce the
/// golden run exactly. A real change of behavior (the assumed pixel noise tripled below) moves
/// several means by many standard errors and fails.
///
/// To accept an intended change, regenerate: VIOMC_UPDATE_GOLDEN=1 ctest -R SweepGolden
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/experiments/run_viomc.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using testing::RunViomc;
using testing::TempPath;

// From the truth: in 4 s trials a start drawn from the prior dominates the NEES, and a
// mis-told pixel noise (ADeliberateDegradationFails) would no longer stand out.
const char* kCommand =
    "sweep --preset tiny --estimators ekf --trials 12 --duration 4 --seed 11 --world-seed 3 "
    "--start-state truth";
const char* kMetrics[] = {"ate_se3_rmse", "rpe_trans_rmse", "rpe_rot_rmse_deg",
                          "scale_factor", "nees_pose_mean", "nees_state_mean"};
constexpr double kZ = 5.0;

std::string GoldenPath() {
  const char* source = std::getenv("VIOMC_SOURCE_DIR");
  return std::string(source ? source : ".") + "/tests/experiments/golden/sweep_tiny_ekf.json";
}

/// summary.csv as "setting/estimator" -> column -> text.
std::map<std::string, std::map<std::string, std::string>> ReadSummary(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) header.push_back(f);
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::map<std::string, std::string> row;
    size_t i = 0;
    for (std::string f; std::getline(s, f, ',') && i < header.size(); ++i) row[header[i]] = f;
    rows[row["setting_name"] + "/" + row["estimator"]] = row;
  }
  return rows;
}

/// Runs the golden sweep with extra options; returns its summary as golden-file JSON.
nlohmann::json RunGoldenSweep(const std::string& extra) {
  const std::string out = TempPath("golden_sweep");
  const auto r = RunViomc(std::string(kCommand) + " --jobs 2 " + extra + " --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json settings = nlohmann::json::object();
  for (const auto& [key, row] : ReadSummary(out + "/summary.csv")) {
    nlohmann::json metrics = nlohmann::json::object();
    for (const char* m : kMetrics) {
      const std::string name = m;
      metrics[name] = {{"mean", std::stod(row.at(name + "_mean"))},
                       {"std", std::stod(row.at(name + "_std"))},
                       {"n", std::stoi(row.at(name + "_n"))}};
    }
    metrics["diverged"] = std::stoi(row.at("diverged"));
    settings[key] = metrics;
  }
  fs::remove_all(out);
  return settings;
}

/// The metrics outside their tolerance, one line each.
std::vector<std::string> Violations(const nlohmann::json& golden, const nlohmann::json& now) {
  std::vector<std::string> out;
  for (const auto& [key, metrics] : golden.items()) {
    if (!now.contains(key)) {
      out.push_back(key + ": missing");
      continue;
    }
    for (const char* m : kMetrics) {
      const auto& g = metrics.at(m);
      const auto& c = now.at(key).at(m);
      const double se = std::sqrt(std::pow(g.at("std").get<double>(), 2) / g.at("n").get<int>() +
                                  std::pow(c.at("std").get<double>(), 2) / c.at("n").get<int>());
      const double diff = c.at("mean").get<double>() - g.at("mean").get<double>();
      if (!(std::abs(diff) <= kZ * se)) {
        std::ostringstream line;
        line << key << " " << m << ": mean " << c.at("mean").get<double>() << ", golden "
             << g.at("mean").get<double>() << " (" << diff / se << " standard errors)";
        out.push_back(line.str());
      }
    }
  }
  return out;
}

TEST(SweepGolden, SummaryMatchesTheGoldenValuesWithinTheMonteCarloSpread) {
  const nlohmann::json now = RunGoldenSweep("");
  if (std::getenv("VIOMC_UPDATE_GOLDEN")) {
    nlohmann::json file = {
        {"command", std::string("viomc ") + kCommand}, {"z", kZ}, {"settings", now}};
    std::ofstream(GoldenPath()) << file.dump(2) << "\n";
    GTEST_SKIP() << "wrote " << GoldenPath();
  }
  std::ifstream in(GoldenPath());
  ASSERT_TRUE(in) << "no golden file " << GoldenPath();
  const nlohmann::json golden = nlohmann::json::parse(in);
  ASSERT_EQ(golden.at("command").get<std::string>(), std::string("viomc ") + kCommand);
  const auto violations = Violations(golden.at("settings"), now);
  for (const std::string& v : violations) ADD_FAILURE() << v;
  EXPECT_EQ(golden.at("settings").size(), now.size());
}

TEST(SweepGolden, ADeliberateDegradationFails) {
  std::ifstream in(GoldenPath());
  ASSERT_TRUE(in) << "no golden file " << GoldenPath();
  const nlohmann::json golden = nlohmann::json::parse(in);
  // The estimator told three times the pixel noise it should assume.
  const auto violations =
      Violations(golden.at("settings"), RunGoldenSweep("--assumed-sigma-scale 3"));
  EXPECT_GE(violations.size(), 2u);
  for (const std::string& v : violations) std::cout << "  degraded: " << v << "\n";
}

}  // namespace
}  // namespace viomc::experiments
