/// The presets are the paper's settings (docs/design.md section 8) with stable indices and names.
#include "experiments/sweep_presets.h"

#include <gtest/gtest.h>

#include <set>

#include "core/errors.h"

namespace viomc::experiments {
namespace {

TEST(SweepPresets, PaperHasTheFourExperiments) {
  const SweepPreset paper = MakePreset("paper");
  ASSERT_EQ(paper.settings.size(), 41u);
  EXPECT_EQ(paper.default_trials, 100);
  EXPECT_EQ(paper.default_duration_s, 0.0);  // the world's 80 s
  EXPECT_EQ(MakePreset("noise").settings.size(), 10u);
  EXPECT_EQ(MakePreset("noise-inflated").settings.size(), 10u);
  EXPECT_EQ(MakePreset("drift").settings.size(), 12u);
  EXPECT_EQ(MakePreset("attribution").settings.size(), 9u);
  for (int i = 0; i < 41; ++i) EXPECT_EQ(paper.settings[i].index, i);
}

TEST(SweepPresets, SettingValuesFollowTheSpec) {
  const auto noise = MakePreset("noise").settings;
  const auto inflated = MakePreset("noise-inflated").settings;
  for (int i = 0; i < 10; ++i) {
    EXPECT_DOUBLE_EQ(noise[i].sigma_px, 0.25 * (i + 1));
    EXPECT_DOUBLE_EQ(noise[i].assumed_sigma_px, noise[i].sigma_px);
    EXPECT_DOUBLE_EQ(inflated[i].sigma_px, 0.25 * (i + 1));
    EXPECT_DOUBLE_EQ(inflated[i].assumed_sigma_px, inflated[i].sigma_px + 0.25);
    EXPECT_EQ(noise[i].drift_px + noise[i].attribution, 0.0);
  }
  const auto drift = MakePreset("drift").settings;
  std::set<std::pair<double, double>> pairs;
  for (const auto& s : drift) {
    EXPECT_EQ(s.sigma_px, 0.0);  // no white noise
    pairs.insert({s.drift_px, s.assumed_sigma_px});
  }
  EXPECT_EQ(pairs.size(), 12u);
  EXPECT_TRUE(pairs.count({0.001, 0.5}) && pairs.count({0.5, 1.0}));
  const auto attribution = MakePreset("attribution").settings;
  EXPECT_DOUBLE_EQ(attribution[0].attribution, 0.0);
  EXPECT_DOUBLE_EQ(attribution[2].attribution, 0.025);
  EXPECT_DOUBLE_EQ(attribution[8].attribution, 0.40);
  for (const auto& s : attribution) {
    EXPECT_EQ(s.sigma_px, 0.0);
    EXPECT_EQ(s.assumed_sigma_px, 0.5);
  }
}

TEST(SweepPresets, EachSettingNamesItsExperiment) {
  // The four experiments of the paper, each one preset of the same name.
  for (const std::string& experiment : ExperimentNames()) {
    for (const SweepSetting& s : MakePreset(experiment).settings) {
      EXPECT_EQ(s.experiment, experiment) << s.name;
    }
  }
  const std::vector<std::string> tiny = {"noise", "drift", "attribution"};
  const auto settings = MakePreset("tiny").settings;
  ASSERT_EQ(settings.size(), tiny.size());
  for (size_t i = 0; i < tiny.size(); ++i) EXPECT_EQ(settings[i].experiment, tiny[i]);
}

TEST(SweepPresets, IndicesAndNamesAreStableAndUnique) {
  const SweepPreset paper = MakePreset("paper");
  std::set<int> indices;
  std::set<std::string> names;
  for (const std::string& preset : PresetNames()) {
    for (const SweepSetting& s : MakePreset(preset).settings) {
      // A setting means the same thing under the same index in every preset.
      if (s.index < 41) {
        EXPECT_EQ(paper.settings[s.index].name, s.name) << preset;
        EXPECT_EQ(paper.settings[s.index].sigma_px, s.sigma_px) << preset;
        EXPECT_EQ(paper.settings[s.index].experiment, s.experiment) << preset;
      }
      EXPECT_EQ(s.name.find_first_of("/, "), std::string::npos) << s.name;
      indices.insert(s.index);
      names.insert(s.name);
    }
  }
  EXPECT_EQ(indices.size(), names.size());
  EXPECT_EQ(paper.settings[0].name, "noise-p0.25");
  EXPECT_EQ(paper.settings[20].name, "drift-b0.001-a0.5");
  EXPECT_EQ(paper.settings[34].name, "attribution-e2.5");
  const SweepPreset quick = MakePreset("quick");
  EXPECT_EQ(quick.settings.size(), 8u);
  EXPECT_EQ(quick.default_duration_s, 15.0);
  EXPECT_EQ(quick.default_trials, 6);
}

TEST(SweepPresets, UnknownPresetListsTheValidOnes) {
  try {
    MakePreset("papper");
    FAIL();
  } catch (const core::InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("--preset", 0), 0u);
    for (const std::string& name : PresetNames()) EXPECT_NE(what.find(name), std::string::npos);
  }
}

}  // namespace
}  // namespace viomc::experiments
