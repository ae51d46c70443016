/// The manifest: round trips and configuration differences naming the option.
#include "experiments/manifest.h"

#include <gtest/gtest.h>

#include "core/errors.h"

namespace viomc::experiments {
namespace {

TEST(Manifest, ManifestRoundTripsAndDifferencesNameTheOption) {
  Manifest m;
  m.program_version = "0.1.0";
  m.preset = "tiny";
  m.configuration = {{"duration", "4"}, {"seed", "0"}};
  m.settings = {SweepSetting{100, "tiny-noise-p1", "noise", 1.0, 0, 0, 1.0}};
  m.estimators = {"ekf"};
  m.trials = 3;
  m.seed = 18446744073709551615ull;
  const Manifest back = Manifest::FromJson(m.ToJson(), "manifest.json");
  EXPECT_EQ(back.ToJson(), m.ToJson());
  EXPECT_EQ(back.seed, m.seed);
  EXPECT_EQ(ConfigurationDifference(m.configuration, back.configuration), "");
  auto other = m.configuration;
  other["duration"] = "5";
  EXPECT_EQ(ConfigurationDifference(m.configuration, other), "--duration is 4 there, 5 here");
  other.erase("duration");
  EXPECT_NE(ConfigurationDifference(m.configuration, other).find("--duration"), std::string::npos);
  EXPECT_THROW(Manifest::FromJson("{}", "manifest.json"), core::InvalidInput);
  // Each setting names one of the paper's experiments.
  EXPECT_NE(m.ToJson().find("\"experiment\": \"noise\""), std::string::npos);
  Manifest unknown = m;
  unknown.settings[0].experiment = "loud";
  try {
    Manifest::FromJson(unknown.ToJson(), "manifest.json");
    ADD_FAILURE() << "an unknown experiment was accepted";
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("unknown experiment 'loud'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace viomc::experiments
