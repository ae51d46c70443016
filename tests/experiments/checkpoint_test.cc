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
  row.estimator = "ekf";
  row.trial = 0;
  row.metrics.diverged = false;
  row.metrics.diverged_reason = "";
  r.rows.push_back(row);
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
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.rows[0].estimator, "ekf");  // canonical order: estimator, then trial
  EXPECT_EQ(back.rows[1].metrics.diverged_reason, "position error 120 m > 100 m");
  EXPECT_TRUE(std::isnan(back.rows[1].metrics.nees_pose_mean));
  EXPECT_EQ(back.rows[1].metrics.wall_time_s, 1.25);
  EXPECT_TRUE(back.sums[0] == r.sums[0]);
  EXPECT_EQ(SerializeSettingResults(back), text);
  // Long lines (beyond any small-string buffer) parse as well.
  SettingResults many = r;
  for (int t = 0; t < 200; ++t) many.trials_done.insert(t);
  EXPECT_EQ(ParseSettingResults(SerializeSettingResults(many), "state").trials_done,
            many.trials_done);
  // A truncated or foreign file is refused, naming where.
  EXPECT_THROW(ParseSettingResults(text.substr(0, text.size() / 2), "state"), core::InvalidInput);
  EXPECT_THROW(ParseSettingResults("hello\n", "state"), core::InvalidInput);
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
