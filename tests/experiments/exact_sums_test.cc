/// Exact sums: fixed-point terms, order-independent sums, non-finite frames.
#include "experiments/exact_sums.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/errors.h"

namespace viomc::experiments {
namespace {

std::vector<evaluation::Vec9> RandomErrors(std::mt19937_64* rng, int frames, double scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<evaluation::Vec9> e(frames);
  for (auto& v : e) {
    for (int i = 0; i < 9; ++i) v[i] = scale * normal(*rng) * std::pow(10.0, -(i % 4));
  }
  return e;
}

TEST(ExactSums, FixedPointRoundsEachTermOnceAndClamps) {
  EXPECT_EQ(ToFixed(1.0), static_cast<Fixed>(1) << kFixedFractionBits);
  EXPECT_EQ(ToFixed(-0.5), -(static_cast<Fixed>(1) << (kFixedFractionBits - 1)));
  EXPECT_EQ(FromFixed(ToFixed(0.1)), 0.1);  // 2^-72 resolution is finer than 0.1's ulp
  EXPECT_EQ(ToFixed(1e300), ToFixed(kFixedTermLimit));
  EXPECT_EQ(ToFixed(-1e300), -ToFixed(kFixedTermLimit));
  for (Fixed f : {Fixed(0), Fixed(-1), ToFixed(kFixedTermLimit) * 1000000, -ToFixed(3.25)}) {
    EXPECT_EQ(FixedFromText(FixedToText(f), "test"), f);
  }
  EXPECT_EQ(FixedToText(-ToFixed(1.0)), "-4722366482869645213696");  // -2^72
  EXPECT_THROW(FixedFromText("12a", "test"), core::InvalidInput);
  EXPECT_THROW(FixedFromText("", "test"), core::InvalidInput);
}

TEST(ExactSums, SumsAreIdenticalInAnyOrderAndGrouping) {
  std::mt19937_64 rng(7);
  std::vector<ExactSums> trials;
  for (int n = 0; n < 12; ++n) {
    // Trials of different lengths (some stop early) and very different magnitudes.
    const auto errors = RandomErrors(&rng, 20 + n % 5, n % 3 == 0 ? 1e-6 : 10.0);
    std::vector<evaluation::Nees> nees(errors.size(), evaluation::Nees{6.0 + n, 9.0 + n});
    trials.push_back(ExactSums::OfTrial(errors, nees));
  }
  ExactSums forward, backward, grouped_a, grouped_b;
  for (const auto& t : trials) forward.Add(t);
  for (auto it = trials.rbegin(); it != trials.rend(); ++it) backward.Add(*it);
  for (size_t i = 0; i < trials.size(); ++i) (i % 2 ? grouped_a : grouped_b).Add(trials[i]);
  grouped_b.Add(grouped_a);
  EXPECT_TRUE(forward == backward);
  EXPECT_TRUE(forward == grouped_b);
  std::vector<int> order(trials.size());
  for (int i = 0; i < static_cast<int>(order.size()); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  ExactSums shuffled;
  for (int i : order) shuffled.Add(trials[i]);
  EXPECT_TRUE(forward == shuffled);
  // Counts follow the trials that reached each frame.
  EXPECT_EQ(forward.frames.front().error_count, 12);
  EXPECT_EQ(forward.frames.back().error_count, 2);  // lengths 24: n = 4, 9
}

TEST(ExactSums, SumsMatchTheFloatingPointSampleCovariance) {
  std::mt19937_64 rng(3);
  ExactSums exact;
  evaluation::ErrorMomentSums reference;
  for (int n = 0; n < 30; ++n) {
    const auto errors = RandomErrors(&rng, 5, 0.01);
    exact.Add(ExactSums::OfTrial(errors, {}));
    reference.Add(errors);
  }
  const auto converted = exact.ToErrorMoments();
  for (size_t t = 0; t < 5; ++t) {
    const evaluation::Mat9 a = converted.Covariance(t), b = reference.Covariance(t);
    EXPECT_LE((a - b).norm(), 1e-12 * b.norm());
  }
}

TEST(ExactSums, NonFiniteFramesAreLeftOutOfTheirSums) {
  std::vector<evaluation::Vec9> errors(3, evaluation::Vec9::Constant(0.5));
  errors[1][4] = std::numeric_limits<double>::quiet_NaN();
  std::vector<evaluation::Nees> nees = {
      {1, 2}, {3, 4}, {std::numeric_limits<double>::infinity(), 1}};
  const ExactSums s = ExactSums::OfTrial(errors, nees);
  EXPECT_EQ(s.frames[0].error_count, 1);
  EXPECT_EQ(s.frames[1].error_count, 0);
  EXPECT_EQ(s.frames[1].sum_eeT[0], 0);
  EXPECT_EQ(s.frames[1].nees_count, 1);
  EXPECT_EQ(s.frames[2].nees_count, 0);
  EXPECT_EQ(s.frames[2].error_count, 1);
}

}  // namespace
}  // namespace viomc::experiments
