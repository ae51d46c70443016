#include "estimators/variant.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "estimators/estimator.h"

namespace viomc::estimators {
namespace {

/// The message of the InvalidInput that `f` throws, or "no error".
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const core::InvalidInput& e) {
    return e.what();
  }
  return "no error";
}

TEST(Variant, ParsesNameBaseAndOverridesInOrder) {
  const Variant v = ParseVariant("swf-k20=swf:swf.window-size=20,swf.loss=none");
  EXPECT_EQ(v.name, "swf-k20");
  EXPECT_EQ(v.base, "swf");
  ASSERT_EQ(v.overrides.size(), 2u);
  EXPECT_EQ(v.overrides[0], std::make_pair(std::string("swf.window-size"), std::string("20")));
  EXPECT_EQ(v.overrides[1], std::make_pair(std::string("swf.loss"), std::string("none")));
  EXPECT_EQ(v.Definition(), "swf-k20=swf:swf.window-size=20,swf.loss=none");
  EXPECT_EQ(ParseVariant(v.Definition()).Definition(), v.Definition());
  const Variant plain = ParseVariant("ekf_copy=ekf");
  EXPECT_EQ(plain.base, "ekf");
  EXPECT_TRUE(plain.overrides.empty());
}

TEST(Variant, ResolveAppliesOverridesOnTopOfTheCommandLinesOptions) {
  EstimatorOptions given;
  given.swf.max_iterations = 7;  // as if --swf.max-iterations 7 were on the command line
  given.ekf.max_features = 33;
  const Variant v =
      ParseVariant("swf-k20=swf:swf.window-size=20,swf.loss=cauchy,swf.free-ended-landmarks=true");
  const EstimatorOptions resolved = v.Resolve(given);
  EXPECT_EQ(resolved.swf.window_size, 20);
  EXPECT_EQ(resolved.swf.loss, swf::Loss::kCauchy);
  EXPECT_TRUE(resolved.swf.free_ended_landmarks);
  EXPECT_EQ(resolved.swf.max_iterations, 7);  // not overridden: the command line's value
  EXPECT_EQ(resolved.ekf.max_features, 33);   // another back-end: untouched
  // No overrides: the given options, field for field, as their texts show.
  std::map<std::string, std::string> a, b;
  AppendVariantTexts({"swf", "swf", {}}, given, &a);
  const Variant same = ParseVariant("same=swf");
  AppendVariantTexts(same, same.Resolve(given), &b);
  EXPECT_FALSE(a.empty());
  for (const auto& [key, value] : a) {
    EXPECT_EQ(b.at("same." + key.substr(4)), value) << key;
  }
  EXPECT_EQ(b.at("same.base"), "swf");
  EXPECT_EQ(a.count("swf.base"), 0u);  // a back-end's own name has no base entry
}

TEST(Variant, BadDefinitionsNameWhatIsWrong) {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"swf-k20", "expected NAME=BASE"},
      {"swf-k20=kalman", "unknown back-end 'kalman' (valid: ekf"},
      {"Swf=swf", "the name 'Swf' is not lower-case"},
      {"=swf", "the name '' is not"},
      {"a.b=swf", "the name 'a.b' is not"},
      {"swf=swf:swf.window-size=20", "'swf' is a back-end's own name"},
      {"k=swf:window-size=20", "window-size is not an option of swf"},
      {"k=swf:ekf.max-features=20", "ekf.max-features is not an option of swf"},
      {"k=swf:swf.nope=1", "swf.nope is not an option of swf"},
      {"k=swf:swf.window-size", "expected OPTION=VALUE, got 'swf.window-size'"},
      {"k=swf:swf.window-size=", "expected OPTION=VALUE"},
      {"k=swf:swf.window-size=20,swf.window-size=30", "swf.window-size is given twice"},
      {"k=swf:swf.window-size=2.5", "window-size '2.5' is not an integer"},
      {"k=swf:swf.window-size=1", "swf.window-size must be in [2, 100] (got 1)"},
      {"k=swf:swf.loss=l2", "loss must be huber, cauchy or none (got 'l2')"},
      {"k=swf:swf.marginalize=1", "marginalize must be true or false (got '1')"},
      {"k=ekf:ekf.max-features=nan", "max-features 'nan' is not"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf([&] { ParseVariant(c.text); });
    EXPECT_EQ(message.rfind("--variant", 0), 0u) << c.text << ": " << message;
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.text << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Variant, SelectionIsCanonicalWithoutRepeatsAndRefusesUnknownNames) {
  const std::vector<Variant> defs = {ParseVariant("swf-k20=swf:swf.window-size=20"),
                                     ParseVariant("ekf-b=ekf:ekf.max-features=40"),
                                     ParseVariant("ekf-a=ekf:ekf.max-features=50")};
  auto names = [](const std::vector<Variant>& vs) {
    std::string text;
    for (const Variant& v : vs) text += v.name + " ";
    return text;
  };
  EXPECT_EQ(names(SelectVariants({"swf-k20", "swf", "ekf-b", "ekf", "ekf-a", "swf"}, defs)),
            "ekf ekf-a ekf-b swf swf-k20 ");
  EXPECT_EQ(names(SelectVariants({"swf", "ekf"}, defs)), "ekf swf ");
  // Empty: the default back-ends, each followed by its variants.
  std::string all, backends;
  for (const std::string& b : DefaultEstimatorNames()) {
    backends += b + " ";
    all += b + " " + (b == "ekf" ? "ekf-a ekf-b " : b == "swf" ? "swf-k20 " : "");
  }
  EXPECT_EQ(names(SelectVariants({}, defs)), all);
  EXPECT_EQ(names(SelectVariants({}, {})), backends);
  const std::string unknown = ErrorOf([&] { SelectVariants({"ekf", "swf-k10"}, defs); });
  EXPECT_EQ(unknown.rfind("--estimators: unknown estimator 'swf-k10' (valid: ekf, swf", 0), 0u)
      << unknown;
  EXPECT_NE(unknown.find(", swf-k20, ekf-b, ekf-a)"), std::string::npos) << unknown;
  std::vector<Variant> twice = defs;
  twice.push_back(ParseVariant("ekf-a=ekf"));
  EXPECT_EQ(ErrorOf([&] { SelectVariants({"ekf"}, twice); }),
            "--variant: 'ekf-a' is defined twice");
  EXPECT_EQ(FindVariant("swf", defs, "estimator").base, "swf");
  EXPECT_EQ(ErrorOf([&] { FindVariant("x", {}, "estimator"); }).rfind("--estimator: unknown", 0),
            0u);
}

}  // namespace
}  // namespace viomc::estimators
