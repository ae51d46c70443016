#include "core/option_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace viomc::core {
namespace {

enum class Shape { kRound, kSquare, kFlat };

struct TestOptions {
  int count = 4;        ///< [1, 10]
  double scale = 0.1;   ///< > 0
  double offset = 0.0;  ///< >= 0
  double ratio = 3e-4;  ///< not checked by the table
  double gain = 1.0;    ///< (0, 5]
  int samples = 0;      ///< 0 or [2, 100]
  bool enabled = true;
  Shape shape = Shape::kSquare;

  static const OptionTable<TestOptions>& Table() {
    using O = TestOptions;
    static const OptionTable<TestOptions> table = {
        {"count", &O::count, InRange(1, 10), "how many"},
        {"scale", &O::scale, Positive(), "m"},
        {"offset", &O::offset, NonNegative(), "m"},
        {"ratio", &O::ratio, CheckedAgainstAnotherField(), ""},
        {"gain", &O::gain, PositiveAtMost(5), ""},
        {"samples", &O::samples, ZeroOrInRange(2, 100), ""},
        {"enabled", &O::enabled, {}, "switch"},
        {"shape", Enum(&O::shape, {"round", "square", "flat"}), {}, "shape:"},
    };
    return table;
  }
};

TEST(OptionTable, ChecksRangesWithTheValidationMessages) {
  TestOptions o;
  std::string why;
  EXPECT_TRUE(CheckOptions(TestOptions::Table(), o, &why)) << why;
  o.count = 0;
  EXPECT_FALSE(CheckOptions(TestOptions::Table(), o, &why));
  EXPECT_EQ(why, "count must be in [1, 10] (got 0)");
  o = TestOptions{};
  o.scale = 0.0;
  EXPECT_FALSE(CheckOptions(TestOptions::Table(), o, &why));
  EXPECT_EQ(why, "scale must be > 0 (got 0)");
  o = TestOptions{};
  o.offset = NAN;
  EXPECT_FALSE(CheckOptions(TestOptions::Table(), o, &why));
  EXPECT_EQ(why, "offset must be >= 0 (got nan)");
  o = TestOptions{};
  for (double gain : {0.0, 5.000001, double(NAN)}) {
    o.gain = gain;
    EXPECT_FALSE(CheckOptions(TestOptions::Table(), o, &why)) << gain;
    EXPECT_EQ(why.rfind("gain must be in (0, 5] (got ", 0), 0u) << why;
  }
  o.gain = 5.0;
  EXPECT_TRUE(CheckOptions(TestOptions::Table(), o, &why)) << why;
  for (int samples : {1, 101, -2}) {
    o.samples = samples;
    EXPECT_FALSE(CheckOptions(TestOptions::Table(), o, &why)) << samples;
    EXPECT_EQ(why, "samples must be 0 or in [2, 100] (got " + std::to_string(samples) + ")");
  }
  for (int samples : {0, 2, 100}) {
    o.samples = samples;
    EXPECT_TRUE(CheckOptions(TestOptions::Table(), o, &why)) << why;
  }
  o = TestOptions{};
  o.ratio = -1e9;  // left to the struct's own check
  EXPECT_TRUE(CheckOptions(TestOptions::Table(), o, &why));
  o.shape = static_cast<Shape>(5);
  EXPECT_FALSE(CheckOptions(TestOptions::Table(), o, &why));
  EXPECT_EQ(why, "shape must be round, square or flat (got '5')");
  EXPECT_FALSE(CheckOptions(TestOptions::Table(), o, nullptr));
}

TEST(OptionTable, FindsOptionsAndEnumNamesByName) {
  const auto& table = TestOptions::Table();
  ASSERT_NE(FindOption(table, "scale"), nullptr);
  EXPECT_STREQ(FindOption(table, "scale")->help, "m");
  EXPECT_EQ(FindOption(table, "no-such-option"), nullptr);
  const auto& shape = std::get<EnumField<TestOptions>>(FindOption(table, "shape")->field);
  EXPECT_EQ(FindName(shape.names, "flat"), 2);
  EXPECT_EQ(FindName(shape.names, "Flat"), -1);
  TestOptions o;
  shape.set(&o, FindName(shape.names, "round"));
  EXPECT_EQ(o.shape, Shape::kRound);
  EXPECT_EQ(JoinNames({"a"}), "a");
  EXPECT_EQ(JoinNames({"a", "b"}), "a or b");
  EXPECT_EQ(NotANameMessage("shape", shape.names, "oval"),
            "shape must be round, square or flat (got 'oval')");
}

TEST(OptionTable, TextIsShortestAndReadsBackExactly) {
  TestOptions o;
  std::map<std::string, std::string> texts;
  AppendOptionTexts(o, "test.", &texts);
  const std::map<std::string, std::string> expected = {
      {"test.count", "4"},     {"test.scale", "0.1"},    {"test.offset", "0"},
      {"test.ratio", "3e-04"}, {"test.enabled", "true"}, {"test.shape", "square"},
      {"test.gain", "1"},      {"test.samples", "0"}};
  EXPECT_EQ(texts, expected);
  // Doubles that decimal text cannot hold exactly read back bit for bit.
  for (double value : {0.1, 1.0 / 3.0, 0.997, 1e-6, 9.81, 5e-6, M_PI, 1e300, 2.5e-308}) {
    o.scale = value;
    const std::string text = OptionText(*FindOption(TestOptions::Table(), "scale"), o);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    EXPECT_LE(text.size(), 24u) << text;
  }
  o.enabled = false;
  EXPECT_EQ(OptionText(*FindOption(TestOptions::Table(), "enabled"), o), "false");
}

}  // namespace
}  // namespace viomc::core
