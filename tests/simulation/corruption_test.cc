#include "simulation/corruption.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace viomc::simulation {
namespace {

using core::FeatureFrame;
using core::Vec2;

/// Frames of n tracks each, where track ids shift by `turnover` per frame (new tracks start).
std::vector<FeatureFrame> Frames(int count, int n, int turnover) {
  std::vector<FeatureFrame> frames(count);
  for (int i = 0; i < count; ++i) {
    frames[i].t_ns = i * 40'000'000LL;
    for (int j = 0; j < n; ++j) {
      const int64_t id = int64_t(i) * turnover + j;
      frames[i].features.push_back({id, Vec2(10.0 + id, 20.0 + 2.0 * id)});
    }
  }
  return frames;
}

TEST(PixelNoise, IsZeroMeanWithTheGivenStd) {
  auto frames = Frames(200, 100, 3);
  const auto perfect = frames;
  PixelNoise noise(1.5, core::RandomStream(1));
  double sum = 0, sum2 = 0, sum_uv = 0;
  int n = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    noise.Apply(&frames[i]);
    for (size_t j = 0; j < frames[i].features.size(); ++j) {
      const Vec2 d = frames[i].features[j].uv - perfect[i].features[j].uv;
      sum += d.x() + d.y();
      sum2 += d.squaredNorm();
      sum_uv += d.x() * d.y();
      n += 2;
    }
  }
  // Standard errors: mean sigma / sqrt(n), variance sigma^2 sqrt(2 / n); 5 of them.
  EXPECT_NEAR(sum / n, 0.0, 5 * 1.5 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n / (1.5 * 1.5), 1.0, 5 * std::sqrt(2.0 / n));
  // u and v are independent draws: over the n / 2 pixels, the mean of du dv / sigma^2 has mean
  // 0 and standard error 1 / sqrt(n / 2). Rules out one draw used for both axes (correlation 1,
  // which the two checks above, on each axis' variance and the summed mean, do not see).
  EXPECT_NEAR(sum_uv / (n / 2) / (1.5 * 1.5), 0.0, 5 / std::sqrt(n / 2.0));
}

TEST(PixelDrift, StartsAtZeroAndWalksWithTheGivenStep) {
  auto frames = Frames(300, 50, 1);  // one track ends and one starts each frame
  const auto perfect = frames;
  PixelDrift drift(0.2, core::RandomStream(2));
  std::map<int64_t, Vec2> last_bias;
  double sum2 = 0;
  int n = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    drift.Apply(&frames[i]);
    for (size_t j = 0; j < frames[i].features.size(); ++j) {
      const int64_t id = frames[i].features[j].track_id;
      const Vec2 b = frames[i].features[j].uv - perfect[i].features[j].uv;
      auto it = last_bias.find(id);
      if (it == last_bias.end()) {
        EXPECT_EQ(b, Vec2::Zero()) << "a new track starts without bias";
      } else {
        sum2 += (b - it->second).squaredNorm();
        n += 2;
      }
      last_bias[id] = b;
    }
  }
  // Increments are N(0, 0.2^2) per axis (up to ~1e-14 of pixel rounding).
  EXPECT_NEAR(sum2 / n / 0.04, 1.0, 5 * std::sqrt(2.0 / n));
}

TEST(Attribution, IsADerangementOfRoundEtaNMeasurements) {
  for (double eta : {0.01, 0.1, 0.4, 1.0}) {
    auto frames = Frames(50, 97, 0);
    const auto perfect = frames;
    Attribution attribution(eta, core::RandomStream(3));
    for (size_t i = 0; i < frames.size(); ++i) {
      attribution.Apply(&frames[i]);
      size_t moved = 0;
      std::vector<std::pair<double, double>> before, after;
      for (size_t j = 0; j < frames[i].features.size(); ++j) {
        ASSERT_EQ(frames[i].features[j].track_id, perfect[i].features[j].track_id);
        moved += frames[i].features[j].uv != perfect[i].features[j].uv;
        before.emplace_back(perfect[i].features[j].uv.x(), perfect[i].features[j].uv.y());
        after.emplace_back(frames[i].features[j].uv.x(), frames[i].features[j].uv.y());
      }
      size_t m = static_cast<size_t>(std::llround(eta * 97));
      if (m == 1) m = 2;
      EXPECT_EQ(moved, m) << eta;  // distinct pixels: every chosen feature changes
      std::sort(before.begin(), before.end());
      std::sort(after.begin(), after.end());
      EXPECT_EQ(before, after) << "measurements are permuted, not invented";
    }
  }
}

TEST(TrackCorruptor, ComponentsDrawFromTheirOwnStreams) {
  // Adding attribution must not change the noise each measurement carries (as a multiset).
  CorruptionOptions noise_only{0.7, 0.0, 0.0}, both{0.7, 0.0, 0.2};
  TrackCorruptor a(noise_only, 5, 1, 2), b(both, 5, 1, 2);
  auto fa = Frames(5, 40, 2), fb = fa;
  for (size_t i = 0; i < fa.size(); ++i) {
    a.Apply(&fa[i]);
    b.Apply(&fb[i]);
    std::vector<double> ua, ub;
    for (size_t j = 0; j < fa[i].features.size(); ++j) {
      ua.push_back(fa[i].features[j].uv.x());
      ub.push_back(fb[i].features[j].uv.x());
    }
    std::sort(ua.begin(), ua.end());
    std::sort(ub.begin(), ub.end());
    EXPECT_EQ(ua, ub);
  }
}

TEST(TrackCorruptor, ZeroOptionsLeaveTracksPerfect) {
  TrackCorruptor none(CorruptionOptions{}, 1, 0, 0);
  auto frames = Frames(3, 10, 1);
  const auto perfect = frames;
  for (auto& f : frames) none.Apply(&f);
  for (size_t i = 0; i < frames.size(); ++i) {
    for (size_t j = 0; j < frames[i].features.size(); ++j) {
      EXPECT_EQ(frames[i].features[j].uv, perfect[i].features[j].uv);
    }
  }
}

TEST(CorruptionOptions, RangesAreChecked) {
  std::string why;
  EXPECT_FALSE((CorruptionOptions{-1, 0, 0}.IsValid(&why)));
  EXPECT_EQ(why.rfind("sigma-px", 0), 0u);
  EXPECT_FALSE((CorruptionOptions{0, 0, 1.5}.IsValid(&why)));
  EXPECT_EQ(why.rfind("attribution", 0), 0u);
  EXPECT_TRUE((CorruptionOptions{1, 0.5, 0.4}.IsValid(&why)));
}

}  // namespace
}  // namespace viomc::simulation
