#include "core/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace viomc::core {
namespace {

TEST(RandomStream, SameSeedSameSequence) {
  RandomStream a(42, "imu_noise", 3, 17), b(42, "imu_noise", 3, 17);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.Normal(), b.Normal());
}

TEST(RandomStream, EveryKeyPartChangesTheSeed) {
  const uint64_t base = DeriveSeed(42, "imu_noise", 3, 17);
  EXPECT_NE(base, DeriveSeed(43, "imu_noise", 3, 17));
  EXPECT_NE(base, DeriveSeed(42, "imu_bias", 3, 17));
  EXPECT_NE(base, DeriveSeed(42, "imu_noise", 4, 17));
  EXPECT_NE(base, DeriveSeed(42, "imu_noise", 3, 18));
  // Swapping setting and trial must not collide either.
  EXPECT_NE(DeriveSeed(42, "x", 1, 2), DeriveSeed(42, "x", 2, 1));
}

TEST(RandomStream, DeriveSeedIsTheDocumentedChain) {
  const uint64_t expected = SplitMix64(SplitMix64(SplitMix64(5 ^ Fnv1a64("tracks")) ^ 2) ^ 9);
  EXPECT_EQ(DeriveSeed(5, "tracks", 2, 9), expected);
  // FNV-1a of the empty string is the offset basis; of "a", the published test vector.
  EXPECT_EQ(Fnv1a64(""), 0xCBF29CE484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xAF63DC4C8601EC8CULL);
}

TEST(RandomStream, NormalHasUnitMomentsWithinStandardErrors) {
  RandomStream rng(11);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  // Standard errors: mean 1/sqrt(n), variance sqrt(2/n), fourth moment sqrt(96/n); 5 sigma bounds.
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
}

TEST(RandomStream, UniformAndBelowAreUniform) {
  RandomStream rng(12);
  const int n = 100000, bins = 10;
  std::vector<int> counts(bins, 0);
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++counts[rng.Below(bins)];
  }
  // Pearson chi-square with 9 dof: P(chi2 > 27.9) = 0.001.
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / bins) * (c - n / bins) / static_cast<double>(n / bins);
  EXPECT_LT(chi2, 27.9);
}

TEST(RandomStream, ShuffleIsAPermutation) {
  RandomStream rng(13);
  std::vector<int> v(100);
  std::iota(v.begin(), v.end(), 0);
  rng.Shuffle(&v);
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_FALSE(std::is_sorted(v.begin(), v.end()));
}

}  // namespace
}  // namespace viomc::core
