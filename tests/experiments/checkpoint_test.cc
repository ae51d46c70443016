/// Checkpoints: exact round trips, merging parts of a setting.
#include "experiments/checkpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/errors.h"

namespace viomc::experiments {
namespace {

SettingResults Example() {
  SettingResults r;
  r.setting_index = 7;
  r.estimators = {"ekf", "swf"};
  r.trials_done = {0, 3};
  TrialRow row;
  row.estimator = "swf";
  row.trial = 3;
  row.metrics.ate_se3_rmse = 0.1;
  row.metrics.nees_pose_mean = std::numeric_limits<double>::quiet_NaN();
  row.metrics.frames = 40;
  row.metrics.diverged = true;
  row.metrics.diverged_reason = "position error 120 m > 100 m";
  row.metrics.wall_time_s = 1.25;
  r.rows.push_back(row);
  row.metrics.diverged = false;
  row.metrics.diverged_reason = "";
  for (const auto& [estimator, trial] :
       {std::pair("ekf", 0), std::pair("ekf", 3), std::pair("swf", 0)}) {
    row.estimator = estimator;
    row.trial = trial;
    r.rows.push_back(row);  // one row per estimator and trial done
  }
  std::vector<evaluation::Vec9> errors(4);
  for (int t = 0; t < 4; ++t) errors[t] = evaluation::Vec9::LinSpaced(-0.3 * t, 1e-3 + t);
  r.sums = {ExactSums::OfTrial(errors, {{1, 2}}), ExactSums()};
  return r;
}

TEST(Checkpoint, RoundTripsExactly) {
  const SettingResults r = Example();
  const std::string text = SerializeSettingResults(r);
  const SettingResults back = ParseSettingResults(text, "state");
  EXPECT_EQ(back.setting_index, 7);
  EXPECT_EQ(back.estimators, r.estimators);
  EXPECT_EQ(back.trials_done, r.trials_done);
  ASSERT_EQ(back.rows.size(), 4u);
  EXPECT_EQ(back.rows[0].estimator, "ekf");  // canonical order: estimator, then trial
  EXPECT_EQ(back.rows[3].metrics.diverged_reason, "position error 120 m > 100 m");
  EXPECT_TRUE(std::isnan(back.rows[3].metrics.nees_pose_mean));
  EXPECT_EQ(back.rows[3].metrics.wall_time_s, 1.25);
  EXPECT_TRUE(back.sums[0] == r.sums[0]);
  EXPECT_EQ(SerializeSettingResults(back), text);
  // Long lines (beyond any small-string buffer) parse as well.
  SettingResults many = r;
  for (int t = 0; t < 200; ++t) {
    if (!many.trials_done.insert(t).second) continue;
    for (const char* e : {"ekf", "swf"}) many.rows.push_back({e, t, r.rows[0].metrics});
  }
  EXPECT_EQ(ParseSettingResults(SerializeSettingResults(many), "state").trials_done,
            many.trials_done);
  // A truncated or foreign file is refused, naming where.
  EXPECT_THROW(ParseSettingResults(text.substr(0, text.size() / 2), "state"), core::InvalidInput);
  EXPECT_THROW(ParseSettingResults("hello\n", "state"), core::InvalidInput);
}

TEST(Checkpoint, EditsThatStillParseAreRefused) {
  const std::string text = SerializeSettingResults(Example());
  // Written with a checksum line; a NaN metric is an empty field, never "nan".
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const size_t end = text.rfind("\nend ");
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(text.size() - end, 1 + 4 + 16 + 1u);
  auto refused = [](const std::string& edited, const std::string& what) {
    try {
      ParseSettingResults(edited, "state/setting-7.txt");
      ADD_FAILURE() << what << " was accepted";
    } catch (const core::InvalidInput& e) {
      EXPECT_EQ(std::string(e.what()).rfind("state/setting-7.txt: ", 0), 0u) << e.what();
    }
  };
  // Each byte changed in turn, of every line: the parser or the checksum refuses it.
  for (size_t i = 0; i < text.size(); i += 7) {
    std::string edited = text;
    edited[i] = edited[i] == '1' ? '2' : '1';
    refused(edited, "byte " + std::to_string(i) + " changed");
  }
  // Cut at any line boundary.
  for (size_t at = text.find('\n'); at + 1 < text.size(); at = text.find('\n', at + 1)) {
    refused(text.substr(0, at + 1), "cut after byte " + std::to_string(at));
  }
  // A version-1 file (before the checksum) is still read, but its rows must match its trials.
  std::string v1 = text.substr(0, end) + "\nend\n";
  v1.replace(v1.find("state 2"), 7, "state 1");
  EXPECT_EQ(ParseSettingResults(v1, "state").rows.size(), 4u);
  const std::string duplicated_row = v1.substr(
      v1.find("\nekf,0,") + 1, v1.find('\n', v1.find("\nekf,0,") + 1) - v1.find("\nekf,0,"));
  std::string twice = v1;
  twice.insert(twice.find("\nekf,0,") + 1, duplicated_row);
  twice.replace(twice.find("rows 4"), 6, "rows 5");
  refused(twice, "a row twice");
  std::string missing = v1;
  missing.erase(missing.find("\nekf,0,") + 1, duplicated_row.size());
  missing.replace(missing.find("rows 4"), 6, "rows 3");
  refused(missing, "a row missing");
}

TEST(Checkpoint, MergeRefusesATrialTwice) {
  SettingResults a = Example();
  SettingResults b = Example();
  EXPECT_THROW(a.Merge(b, "shard"), core::InvalidInput);
  b.trials_done = {1};
  b.rows.clear();
  a.Merge(b, "shard");
  EXPECT_EQ(a.trials_done.size(), 3u);
  EXPECT_EQ(a.sums[0].frames[0].error_count, 2);
}

}  // namespace
}  // namespace viomc::experiments
