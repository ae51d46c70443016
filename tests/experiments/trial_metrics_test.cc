/// The metric table: the columns trials.csv has always had, round trips of the fields, the failed
/// trial's row, the divergence texts and metrics.json's keys.
#include "experiments/trial_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::experiments {
namespace {

TEST(TrialMetrics, ColumnsAreTrialsCsvsInOrderWithUniqueNames) {
  EXPECT_EQ(MetricFieldsHeader(),
            ",ate_se3_rmse,ate_posyaw_rmse,ate_none_rmse,rpe_trans_rmse,rpe_rot_rmse_deg,"
            "scale_factor,nees_pose_mean,nees_state_mean,nees_pose_in_band,"
            "final_position_error_m,frames,features_in_state_mean,gating_rejections,"
            "nees_roll_pitch_mean,nees_yaw_mean,nees_position_mean,nees_velocity_mean,diverged,"
            "diverged_reason");
  std::set<std::string> names;
  for (const MetricColumn& c : TrialMetricColumns()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_NE((c.real == nullptr), (c.integer == nullptr)) << c.name;
    EXPECT_GT(std::string(c.brief).size(), 5u) << c.name;
  }
  EXPECT_EQ(MetricFieldCount(), TrialMetricColumns().size() + 2);
}

TEST(TrialMetrics, FieldsRoundTripAndTheReasonIsOneCsvField) {
  TrialMetrics m;
  m.ate_se3_rmse = 0.125;
  m.nees_pose_mean = std::nan("");
  m.frames = 101;
  m.gating_rejections = 7;
  m.diverged = true;
  m.diverged_reason = "exception: a, b\nc";
  std::string text = "x";
  AppendMetricFields(m, &text);
  // An undefined (NaN) metric is an empty field, never "nan" (docs/design.md section 2.7).
  EXPECT_EQ(text, "x,0.125,0,0,0,0,0,,0,0,0,101,0,7,0,0,0,0,1,exception: a; b;c");
  const auto fields = core::SplitFields(text, ',');
  ASSERT_EQ(fields.size(), MetricFieldCount() + 1);
  TrialMetrics back;
  ParseMetricFields(fields, 1, "row", &back);
  EXPECT_EQ(back.ate_se3_rmse, 0.125);
  EXPECT_TRUE(std::isnan(back.nees_pose_mean));
  EXPECT_EQ(back.frames, 101);
  EXPECT_EQ(back.gating_rejections, 7);
  EXPECT_TRUE(back.diverged);
  EXPECT_EQ(back.diverged_reason, "exception: a; b;c");
  EXPECT_THROW(ParseMetricFields(fields, 2, "row", &back), core::InvalidInput);
  // What older versions wrote still reads.
  EXPECT_TRUE(std::isnan(ParseMetricNumber("nan", "row")));
  EXPECT_TRUE(std::isnan(ParseMetricNumber("-nan", "row")));
  EXPECT_TRUE(std::isinf(ParseMetricNumber("inf", "row")));
}

TEST(TrialMetrics, AFailedTrialIsNanWithZeroCountsAndTheExceptionText) {
  const TrialMetrics m = TrialMetrics::Failed("boom");
  for (const MetricColumn& c : TrialMetricColumns()) {
    if (c.IsInteger()) {
      EXPECT_EQ(c.Value(m), 0.0) << c.name;
    } else {
      EXPECT_TRUE(std::isnan(c.Value(m))) << c.name;
    }
  }
  EXPECT_TRUE(m.diverged);
  EXPECT_EQ(m.diverged_reason, "exception: boom");
  EXPECT_TRUE(std::isnan(m.WallTimePerFrameMs()));
}

TEST(TrialMetrics, DivergenceTextsAreTheRecordedOnes) {
  EXPECT_EQ(DivergenceText(Divergence::kNone), "");
  EXPECT_EQ(DivergenceText(Divergence::kNonFiniteState), "non-finite state");
  EXPECT_EQ(DivergenceText(Divergence::kNonFiniteCovariance), "non-finite covariance");
  EXPECT_EQ(DivergenceText(Divergence::kCovarianceNotPositiveDefinite),
            "covariance not positive definite");
  EXPECT_EQ(DivergenceText(Divergence::kPositionError, "120 m > 100 m"),
            "position error 120 m > 100 m");
  EXPECT_EQ(DivergenceText(Divergence::kException, "x"), "exception: x");
}

TEST(TrialMetrics, JsonListsAccuracyDivergenceCountersThenTheRun) {
  TrialMetrics m;
  m.frames = 4;
  m.wall_time_s = 2;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(m.ToJson());
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  const std::vector<std::string> expected = {"ate_se3_rmse",
                                             "ate_posyaw_rmse",
                                             "ate_none_rmse",
                                             "rpe_trans_rmse",
                                             "rpe_rot_rmse_deg",
                                             "scale_factor",
                                             "nees_pose_mean",
                                             "nees_state_mean",
                                             "nees_pose_in_band",
                                             "final_position_error_m",
                                             "nees_roll_pitch_mean",
                                             "nees_yaw_mean",
                                             "nees_position_mean",
                                             "nees_velocity_mean",
                                             "diverged",
                                             "diverged_reason",
                                             "features_in_state_mean",
                                             "gating_rejections",
                                             "frames",
                                             "wall_time_s",
                                             "wall_time_per_frame_ms"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(j["frames"], 4);
  EXPECT_EQ(j["wall_time_per_frame_ms"], 500.0);
}

}  // namespace
}  // namespace viomc::experiments
