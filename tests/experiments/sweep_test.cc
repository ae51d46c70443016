/// The sweep runner in-process on the tiny preset with a 2 s world: byte-identical files whatever
/// the thread count, shard split or resume point; failures recorded; folders never clobbered.
#include "experiments/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "experiments/merge.h"
#include "tests/testing/files.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using testing::DeterministicSweepFiles;
using testing::ReadText;

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() /
            ("viomc_sweep_test_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base_);
    fs::create_directories(base_);
  }
  void TearDown() override { fs::remove_all(base_); }

  SweepOptions Tiny() const {
    SweepOptions o;
    o.preset = "tiny";
    o.estimators = {"ekf"};
    o.trials = 4;
    o.world.trajectory.duration_s = 2.0;
    o.progress = ProgressMode::kQuiet;
    o.checkpoint_interval_s = 0.05;
    return o;
  }
  std::string Dir(const std::string& name) const { return (base_ / name).string(); }

  static void ExpectSameFiles(const std::string& a, const std::string& b) {
    const auto fa = DeterministicSweepFiles(a), fb = DeterministicSweepFiles(b);
    ASSERT_EQ(fa.size(), fb.size());
    for (const auto& [name, content] : fa) {
      ASSERT_TRUE(fb.count(name)) << name;
      EXPECT_FALSE(content.empty()) << name;
      EXPECT_TRUE(content == fb.at(name)) << name << " differs between " << a << " and " << b;
    }
  }

  fs::path base_;
};

TEST_F(SweepTest, ThreadsShardsAndResumeGiveByteIdenticalFiles) {
  SweepOptions one = Tiny();
  const SweepResult r1 = RunSweep(Dir("jobs1"), one);
  EXPECT_TRUE(r1.complete);
  EXPECT_EQ(r1.units_total, 12);
  EXPECT_EQ(r1.estimator_trials, 12);
  ASSERT_EQ(r1.summaries.size(), 3u);

  SweepOptions three = Tiny();
  three.jobs = 3;
  RunSweep(Dir("jobs3"), three);
  ExpectSameFiles(Dir("jobs1"), Dir("jobs3"));

  // Shards 0..2 of 3, merged in any order.
  std::vector<std::string> shards;
  for (int s = 0; s < 3; ++s) {
    SweepOptions o = Tiny();
    o.jobs = 2;
    o.shard = s;
    o.num_shards = 3;
    const SweepResult r = RunSweep(Dir("shard" + std::to_string(s)), o);
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.units_total, 4);
    EXPECT_TRUE(r.summaries.empty());  // a shard alone has no summary
    shards.insert(shards.begin(), Dir("shard" + std::to_string(s)));
  }
  const MergeResult merged = MergeShards(Dir("merged"), shards);
  EXPECT_EQ(merged.units, 12);
  ExpectSameFiles(Dir("jobs1"), Dir("merged"));

  // Stopped after a few units (as an interrupted run), then resumed, twice.
  SweepOptions stop = Tiny();
  stop.jobs = 2;
  stop.stop_after_units = 3;
  const SweepResult partial = RunSweep(Dir("resumed"), stop);
  EXPECT_FALSE(partial.complete);
  EXPECT_TRUE(partial.interrupted);
  EXPECT_FALSE(fs::exists(Dir("resumed") + "/summary.csv"));
  stop.resume = true;
  stop.stop_after_units = 4;
  const SweepResult second = RunSweep(Dir("resumed"), stop);
  EXPECT_EQ(second.units_before, 3);
  EXPECT_EQ(second.units_run, 4);
  stop.stop_after_units = -1;
  const SweepResult last = RunSweep(Dir("resumed"), stop);
  EXPECT_EQ(last.units_before, 7);
  EXPECT_EQ(last.units_run, 5);
  EXPECT_TRUE(last.complete);
  ExpectSameFiles(Dir("jobs1"), Dir("resumed"));
  // Resuming a finished sweep runs nothing and changes nothing.
  const SweepResult again = RunSweep(Dir("resumed"), stop);
  EXPECT_EQ(again.units_run, 0);
  ExpectSameFiles(Dir("jobs1"), Dir("resumed"));
}

/// The rows of a trials.csv by estimator, each row without its estimator column (the 7th).
std::map<std::string, std::vector<std::string>> RowsByEstimator(const std::string& text) {
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    size_t start = 0;
    for (int comma = 0; comma < 6; ++comma) start = line.find(',', start) + 1;
    const size_t end = line.find(',', start);
    rows[line.substr(start, end - start)].push_back(line.substr(0, start) + line.substr(end + 1));
  }
  return rows;
}

// Variants run on the same trials as their base: at the base's own options a variant gives the
// base's numbers to the bit, whatever the threads or shards; other options other numbers; and
// the manifest pins each variant's resolved options, so a resume with another definition fails.
TEST_F(SweepTest, VariantsArePairedWithTheirBaseAndPinnedByTheManifest) {
  const int features = estimators::ekf::EkfOptions{}.max_features;
  SweepOptions o = Tiny();
  o.trials = 2;  // 3 settings x 2 trials x 3 estimators: short enough for the sanitizer run
  o.estimators = {"ekf-same", "ekf", "ekf-few"};
  o.variants = {
      estimators::ParseVariant("ekf-same=ekf:ekf.max-features=" + std::to_string(features)),
      estimators::ParseVariant("ekf-few=ekf:ekf.max-features=8")};
  const SweepResult r = RunSweep(Dir("one"), o);
  EXPECT_EQ(r.estimator_trials, 18);
  const auto rows = RowsByEstimator(ReadText(Dir("one") + "/trials.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows.at("ekf").size(), 6u);
  EXPECT_EQ(rows.at("ekf"), rows.at("ekf-same"));
  EXPECT_NE(rows.at("ekf"), rows.at("ekf-few"));
  EXPECT_EQ(ReadText(Dir("one") + "/stats/tiny-noise-p1.ekf.csv"),
            ReadText(Dir("one") + "/stats/tiny-noise-p1.ekf-same.csv"));
  // Canonical order: the base, then its variants by name.
  const std::string trials = ReadText(Dir("one") + "/trials.csv");
  EXPECT_LT(trials.find(",ekf,0,"), trials.find(",ekf-few,0,"));
  EXPECT_LT(trials.find(",ekf-few,0,"), trials.find(",ekf-same,0,"));
  const std::string manifest = ReadText(Dir("one") + "/manifest.json");
  EXPECT_NE(manifest.find("\"ekf-few.max-features\": \"8\""), std::string::npos);
  EXPECT_NE(manifest.find("\"ekf-few.base\": \"ekf\""), std::string::npos);
  EXPECT_NE(manifest.find("\"ekf-same.gate-probability\""), std::string::npos);

  std::vector<std::string> shards;
  for (int s = 0; s < 2; ++s) {
    SweepOptions shard = o;
    shard.jobs = 2;
    shard.shard = s;
    shard.num_shards = 2;
    RunSweep(Dir("shard" + std::to_string(s)), shard);
    shards.push_back(Dir("shard" + std::to_string(s)));
  }
  MergeShards(Dir("merged"), shards);
  ExpectSameFiles(Dir("one"), Dir("merged"));

  SweepOptions other = o;
  other.resume = true;
  other.variants[1] = estimators::ParseVariant("ekf-few=ekf:ekf.max-features=9");
  try {
    RunSweep(Dir("one"), other);
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("--ekf-few.max-features is 8 there, 9 here"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(SweepTest, RowsAreCanonicalAndCarryTheSettingParameters) {
  RunSweep(Dir("a"), Tiny());
  std::istringstream trials(ReadText(Dir("a") + "/trials.csv"));
  std::string line;
  std::getline(trials, line);
  EXPECT_EQ(line.rfind("setting,setting_name,sigma_px,drift_px,attribution,assumed_sigma_px,"
                       "estimator,trial,seed,ate_se3_rmse",
                       0),
            0u);
  std::vector<std::string> rows;
  while (std::getline(trials, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[0].rfind("100,tiny-noise-p1,1,0,0,1,ekf,0,0,", 0), 0u);
  EXPECT_EQ(rows[3].rfind("100,tiny-noise-p1,1,0,0,1,ekf,3,0,", 0), 0u);
  EXPECT_EQ(rows[11].rfind("102,tiny-attribution-e10,0,0,0.1,0.5,ekf,3,0,", 0), 0u);
  // Timings have the same keys, kept apart.
  const std::string timings = ReadText(Dir("a") + "/timings.csv");
  EXPECT_EQ(timings.rfind("setting,setting_name,estimator,trial,wall_time_s", 0), 0u);
  EXPECT_EQ(std::count(timings.begin(), timings.end(), '\n'), 14);  // + the median row
  // The summary has one line per setting and estimator.
  const std::string summary = ReadText(Dir("a") + "/summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 4);
  EXPECT_NE(summary.find("tail_lower"), std::string::npos);
  EXPECT_NE(summary.find("cov_norm_mean_sample"), std::string::npos);
  // A different seed gives different trials.
  SweepOptions other = Tiny();
  other.seed = 1;
  RunSweep(Dir("b"), other);
  EXPECT_NE(ReadText(Dir("a") + "/trials.csv"), ReadText(Dir("b") + "/trials.csv"));
}

/// The trial rows and the median rows of a timings.csv, by estimator: (wall_time_s, ms_per_frame).
struct TimingsFile {
  std::map<std::string, std::vector<std::pair<double, double>>> trials;
  std::map<std::string, std::pair<double, double>> medians;
};

TimingsFile ReadTimings(const std::string& text) {
  TimingsFile t;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    EXPECT_EQ(f.size(), 7u) << line;
    if (f.size() != 7) continue;
    const std::pair<double, double> v(std::stod(f[4]), std::stod(f[6]));
    if (f[3] == "median") {
      EXPECT_EQ(f[0], "all");
      EXPECT_EQ(f[1], "all");
      EXPECT_TRUE(t.medians.emplace(f[2], v).second) << "two median rows for " << f[2];
    } else {
      EXPECT_TRUE(t.medians.empty()) << "a trial row after the median rows: " << line;
      t.trials[f[2]].push_back(v);
    }
  }
  return t;
}

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST_F(SweepTest, TimingsEndWithEachEstimatorsMedianPerTrialAndPerFrame) {
  SweepOptions o = Tiny();
  o.estimators = {"ekf", "swf"};
  o.jobs = 2;
  const SweepResult r = RunSweep(Dir("a"), o);
  const TimingsFile t = ReadTimings(ReadText(Dir("a") + "/timings.csv"));
  ASSERT_EQ(r.timings.size(), 2u);
  ASSERT_EQ(t.medians.size(), 2u);
  const std::string report = r.BriefReport();
  for (const EstimatorTiming& e : r.timings) {
    SCOPED_TRACE(e.estimator);
    ASSERT_EQ(t.trials.count(e.estimator), 1u);
    const auto& rows = t.trials.at(e.estimator);
    EXPECT_EQ(e.trials, 12);
    ASSERT_EQ(rows.size(), 12u);
    std::vector<double> trial_s, frame_ms;
    for (const auto& [s, ms] : rows) {
      trial_s.push_back(s);
      frame_ms.push_back(ms);
    }
    // The file's numbers are rounded to text; the result's are exact.
    EXPECT_NEAR(e.median_trial_s, MedianOf(trial_s), 1e-9 + 1e-6 * e.median_trial_s);
    EXPECT_NEAR(e.median_frame_ms, MedianOf(frame_ms), 1e-9 + 1e-6 * e.median_frame_ms);
    EXPECT_GT(e.median_trial_s, 0.0);
    EXPECT_NEAR(t.medians.at(e.estimator).first, e.median_trial_s, 1e-6 * e.median_trial_s);
    EXPECT_NEAR(t.medians.at(e.estimator).second, e.median_frame_ms, 1e-6 * e.median_frame_ms);
    EXPECT_NE(report.find(e.BriefReport()), std::string::npos) << report;
  }
  EXPECT_NE(report.find("swf: 12 trials, median "), std::string::npos) << report;
  EXPECT_NE(report.find(" ms per frame"), std::string::npos) << report;

  // Shards each end with their own medians; the merge's are over every trial again.
  std::vector<std::string> shards;
  for (int s = 0; s < 2; ++s) {
    SweepOptions part = o;
    part.shard = s;
    part.num_shards = 2;
    const SweepResult p = RunSweep(Dir("shard" + std::to_string(s)), part);
    ASSERT_EQ(p.timings.size(), 2u);
    EXPECT_EQ(p.timings[0].trials, 6);
    shards.push_back(Dir("shard" + std::to_string(s)));
  }
  const MergeResult merged = MergeShards(Dir("merged"), shards);
  ASSERT_EQ(merged.timings.size(), 2u);
  const TimingsFile m = ReadTimings(ReadText(Dir("merged") + "/timings.csv"));
  for (const EstimatorTiming& e : merged.timings) {
    SCOPED_TRACE(e.estimator);
    EXPECT_EQ(e.trials, 12);
    ASSERT_EQ(m.trials.at(e.estimator).size(), 12u);
    std::vector<double> trial_s;
    for (const auto& row : m.trials.at(e.estimator)) trial_s.push_back(row.first);
    EXPECT_NEAR(e.median_trial_s, MedianOf(trial_s), 1e-9 + 1e-6 * e.median_trial_s);
    EXPECT_NE(merged.BriefReport().find(e.BriefReport()), std::string::npos);
  }
}

TEST_F(SweepTest, DivergedAndFailingTrialsAreRecordedAndTheSweepGoesOn) {
  SweepOptions o = Tiny();
  o.run.divergence_position_m = 1e-4;  // every trial diverges within a few frames
  const SweepResult r = RunSweep(Dir("diverged"), o);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.diverged, 12);
  const std::string trials = ReadText(Dir("diverged") + "/trials.csv");
  EXPECT_NE(trials.find(",1,position error"), std::string::npos);

  // An assumed noise beyond what the estimator accepts (1 px x 150 > 100 px) makes the first
  // setting's trials throw; the others (0.5 px x 150) run.
  SweepOptions bad = Tiny();
  bad.assumed_sigma_scale = 150;
  const SweepResult b = RunSweep(Dir("failing"), bad);
  EXPECT_TRUE(b.complete);
  EXPECT_EQ(b.failed, 4);
  const std::string failing = ReadText(Dir("failing") + "/trials.csv");
  // Their metrics are empty fields, never "nan".
  EXPECT_NE(failing.find("100,tiny-noise-p1,1,0,0,1,ekf,0,0,,"), std::string::npos);
  EXPECT_EQ(failing.find("nan"), std::string::npos);
  EXPECT_NE(failing.find(",1,exception: "), std::string::npos);
  const std::string summary = ReadText(Dir("failing") + "/summary.csv");
  EXPECT_NE(summary.find("100,tiny-noise-p1,1,0,0,1,ekf,4,4,"), std::string::npos);
}

TEST_F(SweepTest, RefusesToOverwriteOrMixConfigurations) {
  RunSweep(Dir("a"), Tiny());
  const auto before = DeterministicSweepFiles(Dir("a"));
  // Another sweep there without --resume.
  try {
    RunSweep(Dir("a"), Tiny());
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  // --resume with another configuration names the option.
  SweepOptions longer = Tiny();
  longer.resume = true;
  longer.world.trajectory.duration_s = 3.0;
  try {
    RunSweep(Dir("a"), longer);
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("--duration is 2 there, 3 here"), std::string::npos)
        << e.what();
  }
  SweepOptions shard = Tiny();
  shard.resume = true;
  shard.num_shards = 2;
  EXPECT_THROW(RunSweep(Dir("a"), shard), core::InvalidInput);
  EXPECT_TRUE(before == DeterministicSweepFiles(Dir("a")));
  // A folder holding something else.
  fs::create_directories(Dir("other"));
  std::ofstream(Dir("other") + "/notes.txt") << "mine";
  EXPECT_THROW(RunSweep(Dir("other"), Tiny()), core::InvalidInput);
  EXPECT_EQ(ReadText(Dir("other") + "/notes.txt"), "mine");
}

TEST_F(SweepTest, InvalidOptionsNameTheOption) {
  auto why = [](const SweepOptions& o) {
    std::string w;
    EXPECT_FALSE(o.IsValid(&w));
    return w;
  };
  SweepOptions o = Tiny();
  std::string w;
  EXPECT_TRUE(o.IsValid(&w)) << w;
  o.preset = "nope";
  EXPECT_EQ(why(o).rfind("preset: unknown preset 'nope' (valid: paper, quick", 0), 0u);
  o = Tiny();
  o.estimators = {"ekf", "kalman"};
  EXPECT_EQ(why(o).rfind("estimators: unknown estimator 'kalman' (valid: ekf", 0), 0u);
  o = Tiny();
  o.trials = 1;
  EXPECT_EQ(why(o), "trials must be 0 or in [2, 1000000] (got 1)");
  o = Tiny();
  o.jobs = 0;
  EXPECT_EQ(why(o), "jobs must be in [1, 1024] (got 0)");
  o = Tiny();
  o.progress = static_cast<ProgressMode>(7);
  EXPECT_EQ(why(o), "progress must be auto, bar, lines or quiet (got '7')");
  o = Tiny();
  o.shard = 2;
  o.num_shards = 2;
  EXPECT_EQ(why(o), "shard must be in [0, num-shards - 1 = 1] (got 2)");
  EXPECT_THROW(RunSweep(Dir("x"), o), core::InvalidInput);
  EXPECT_FALSE(fs::exists(Dir("x")));
}

TEST_F(SweepTest, MergeChecksShardsCoverEveryTrialOnce) {
  std::vector<std::string> shards;
  for (int s = 0; s < 3; ++s) {
    SweepOptions o = Tiny();
    o.shard = s;
    o.num_shards = 3;
    if (s == 2) o.stop_after_units = 1;  // incomplete
    RunSweep(Dir("s" + std::to_string(s)), o);
  }
  auto message = [&](const std::vector<std::string>& dirs) {
    try {
      MergeShards(Dir("m"), dirs);
    } catch (const core::InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({Dir("s0"), Dir("s2")}).find("missing shard(s) 1 of 3"), std::string::npos);
  EXPECT_NE(message({Dir("s0"), Dir("s1"), Dir("s0")}).find("both shard 0"), std::string::npos);
  EXPECT_NE(message({Dir("s0"), Dir("s1"), Dir("s2")}).find("misses 3 of 4 trials"),
            std::string::npos);
  SweepOptions other = Tiny();
  other.seed = 5;
  other.shard = 1;
  other.num_shards = 3;
  RunSweep(Dir("o1"), other);
  EXPECT_NE(message({Dir("s0"), Dir("o1")}).find("--seed is 0 there, 5 here"), std::string::npos);
  EXPECT_FALSE(fs::exists(Dir("m")));
}

}  // namespace
}  // namespace viomc::experiments
