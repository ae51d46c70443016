#include "evaluation/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "evaluation/chi_square.h"

namespace viomc::evaluation {
namespace {

// All expected values below are worked out by hand from the definitions in statistics.h; the
// tolerances (1e-12) only absorb double rounding of a handful of operations.

TEST(StatisticsTest, SummarizeSmallSet) {
  const ErrorStatistics s = Summarize({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_NEAR(s.mean, 2.5, 1e-12);
  EXPECT_NEAR(s.rmse, std::sqrt(30.0 / 4.0), 1e-12);  // (1 + 4 + 9 + 16) / 4
  EXPECT_NEAR(s.std, std::sqrt(1.25), 1e-12);         // population: (2.25 + 0.25) * 2 / 4
  EXPECT_NEAR(s.median, 2.5, 1e-12);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  const ErrorStatistics empty = Summarize({});
  EXPECT_EQ(empty.count, 0u);
  EXPECT_TRUE(std::isnan(empty.rmse));
}

TEST(StatisticsTest, PercentileIsNumpyLinear) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8, 9, 100};
  EXPECT_NEAR(PercentileOfSorted(x, 25), 3.25, 1e-12);  // h = 2.25
  EXPECT_NEAR(PercentileOfSorted(x, 50), 5.5, 1e-12);   // h = 4.5
  EXPECT_NEAR(PercentileOfSorted(x, 75), 7.75, 1e-12);  // h = 6.75
  EXPECT_EQ(PercentileOfSorted(x, 0), 1.0);
  EXPECT_EQ(PercentileOfSorted(x, 100), 100.0);
}

TEST(StatisticsTest, BoxPlotWithOneFlier) {
  const BoxPlotStats b = ComputeBoxPlot({100, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  EXPECT_NEAR(b.q1, 3.25, 1e-12);
  EXPECT_NEAR(b.median, 5.5, 1e-12);
  EXPECT_NEAR(b.q3, 7.75, 1e-12);
  EXPECT_NEAR(b.iqr, 4.5, 1e-12);
  EXPECT_EQ(b.whisker_high, 9.0);  // reach 7.75 + 6.75 = 14.5
  EXPECT_EQ(b.whisker_low, 1.0);   // reach 3.25 - 6.75 = -3.5
  ASSERT_EQ(b.fliers.size(), 1u);
  EXPECT_EQ(b.fliers[0], 100.0);
  EXPECT_NEAR(b.mean, 14.5, 1e-12);
}

TEST(StatisticsTest, BoxPlotFencesAreInclusive) {
  // q1 = 1, q3 = 3, iqr = 2: the fences -2 and 6 fall on data, which are whisker ends.
  const BoxPlotStats b = ComputeBoxPlot({-2, 1, 2, 3, 6});
  EXPECT_EQ(b.whisker_low, -2.0);
  EXPECT_EQ(b.whisker_high, 6.0);
  EXPECT_TRUE(b.fliers.empty());
}

TEST(StatisticsTest, BoxPlotWhiskerClampsToTheBox) {
  // q1 = 0, q3 = 0 + 0.25 * 10 = 2.5 (h = 5.25); the largest datum within 6.25 is 0 < q3.
  const BoxPlotStats b = ComputeBoxPlot({0, 0, 0, 0, 0, 0, 10, 10});
  EXPECT_NEAR(b.q3, 2.5, 1e-12);
  EXPECT_EQ(b.whisker_high, 2.5);
  EXPECT_EQ(b.whisker_low, 0.0);
  EXPECT_EQ(b.fliers.size(), 2u);
}

TEST(StatisticsTest, WilsonEndpointsSolveTheScoreEquation) {
  // The Wilson bounds are the two roots p of (k/n - p)^2 = z^2 p (1 - p) / n.
  const double z = TwoSidedNormalQuantile(0.95);
  for (auto [k, n] : {std::pair<size_t, size_t>{3, 100}, {50, 100}, {1, 7}}) {
    const BinomialProportion w = WilsonInterval(k, n);
    const double f = static_cast<double>(k) / n;
    for (double p : {w.lower, w.upper}) {
      EXPECT_NEAR((f - p) * (f - p), z * z * p * (1.0 - p) / n, 1e-14) << k << "/" << n;
    }
    EXPECT_LT(w.lower, f);
    EXPECT_GT(w.upper, f);
  }
  const BinomialProportion zero = WilsonInterval(0, 100);
  EXPECT_EQ(zero.lower, 0.0);
  EXPECT_NEAR(zero.upper, z * z / (100.0 + z * z), 1e-14);
}

TEST(StatisticsTest, TailProbabilityCountsTrialsAboveTwiceTheMean) {
  // Mean 2, threshold 4: only the 11 is above.
  const BinomialProportion p = TailProbability({1, 1, 1, 1, 1, 1, 1, 1, 1, 11});
  EXPECT_EQ(p.successes, 1u);
  EXPECT_EQ(p.trials, 10u);
  EXPECT_NEAR(p.fraction, 0.1, 1e-15);
}

}  // namespace
}  // namespace viomc::evaluation

namespace viomc::evaluation {
namespace {

// The t quantiles with 1 and 2 degrees of freedom have closed forms, which rule out a wrong
// degree of freedom (n instead of n - 1), a population instead of a sample std, or a one-sided
// quantile: t_1(p) = tan(pi (p - 1/2)) (Cauchy), t_2(p) = (2p - 1) / sqrt(2 p (1 - p)).
TEST(StatisticsTest, PairedDifferenceIntervalMatchesClosedFormTQuantiles) {
  const double pi = std::acos(-1.0), p = 0.975;
  // n = 2: d = {1, 4}, mean 2.5, s / sqrt(n) = |4 - 1| / 2.
  PairedDifference two = PairedDifferenceOf({3.0, 10.0}, {2.0, 6.0});
  EXPECT_EQ(two.count, 2u);
  EXPECT_DOUBLE_EQ(two.mean, 2.5);
  EXPECT_NEAR(two.upper - two.mean, std::tan(pi * (p - 0.5)) * 1.5, 1e-9);
  EXPECT_NEAR(two.mean - two.lower, std::tan(pi * (p - 0.5)) * 1.5, 1e-9);
  // n = 3: d = {1, 2, 6}, mean 3, s^2 = (4 + 1 + 9) / 2 = 7.
  PairedDifference three = PairedDifferenceOf({1.0, 2.0, 6.0}, {0.0, 0.0, 0.0});
  const double t2 = (2 * p - 1) / std::sqrt(2 * p * (1 - p));
  EXPECT_DOUBLE_EQ(three.mean, 3.0);
  EXPECT_NEAR(three.upper, 3.0 + t2 * std::sqrt(7.0 / 3.0), 1e-9);
  // Another confidence: 0.5 with 1 dof is tan(pi / 4) = 1.
  PairedDifference half = PairedDifferenceOf({3.0, 10.0}, {2.0, 6.0}, 0.5);
  EXPECT_NEAR(half.upper - half.mean, 1.5, 1e-12);
}

TEST(StatisticsTest, PairedDifferenceSkipsUnpairedValuesAndCancelsSharedSpread) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  PairedDifference d = PairedDifferenceOf({1.0, nan, 5.0, 2.0}, {0.0, 1.0, inf, 1.0});
  EXPECT_EQ(d.count, 2u);  // only trials 0 and 3 have both values
  EXPECT_DOUBLE_EQ(d.mean, 1.0);
  EXPECT_DOUBLE_EQ(d.lower, 1.0);  // both differences are 1: zero spread
  EXPECT_DOUBLE_EQ(d.upper, 1.0);
  PairedDifference one = PairedDifferenceOf({2.0}, {1.0});
  EXPECT_EQ(one.count, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 1.0);
  EXPECT_TRUE(std::isnan(one.lower) && std::isnan(one.upper));
  EXPECT_TRUE(std::isnan(PairedDifferenceOf({nan}, {1.0}).mean));
  EXPECT_THROW(PairedDifferenceOf({1.0}, {1.0, 2.0}), std::invalid_argument);
  // A spread of 1 shared by both, a difference of 1e-3 with a spread of 1e-5: the interval is
  // that of the 1e-5 spread, far inside +-1e-3, though the unpaired spreads overlap entirely.
  std::vector<double> a, b;
  for (int i = 0; i < 20; ++i) {
    const double shared = std::sin(1.7 * i), own = 1e-5 * std::cos(2.3 * i);
    b.push_back(shared);
    a.push_back(shared + 1e-3 + own);
  }
  const PairedDifference paired = PairedDifferenceOf(a, b);
  EXPECT_NEAR(paired.mean, 1e-3, 1e-5);
  EXPECT_GT(paired.lower, 0.9e-3);
  EXPECT_LT(paired.upper, 1.1e-3);
  EXPECT_NE(paired.BriefReport().find("(95% t, n = 20)"), std::string::npos)
      << paired.BriefReport();
}

}  // namespace
}  // namespace viomc::evaluation
