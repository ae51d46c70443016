#include "evaluation/excitation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/random.h"

namespace viomc::evaluation {
namespace {

TEST(MinimumExcitation, ASignalAlongOneLineIsNotExciting) {
  const Vec3 axis = Vec3(1, 2, -0.5).normalized();
  std::vector<Vec3> f;
  for (int i = 0; i < 100; ++i) f.push_back(std::sin(0.1 * i) * 3.0 * axis);
  Vec3 worst;
  EXPECT_LT(MinimumExcitation(f, &worst), 1e-7);
  EXPECT_GT(std::abs(worst.dot(axis)), 1.0 - 1e-12);
}

TEST(MinimumExcitation, MatchesTheClosedFormOfThreeOrthogonalSamples) {
  // f in {a e1, b e2, c e3} with a <= bc / sqrt(b^2 + c^2): sup_t |f x x| over unit x in the e2-e3
  // plane at angle t from e3 is max(b cos t, c sin t), minimal where they meet, at
  // m = b c / sqrt(b^2 + c^2); directions off that plane only raise the b or c term.
  const double a = 0.5, b = 2.0, c = 3.0;
  const std::vector<Vec3> f = {a * Vec3::UnitX(), b * Vec3::UnitY(), c * Vec3::UnitZ()};
  EXPECT_NEAR(MinimumExcitation(f), b * c / std::sqrt(b * b + c * c), 1e-9);
}

TEST(MinimumExcitation, IsotropicCloudIsExcitedInEveryDirection) {
  // Many directions of equal length r: for any x, some sample is nearly orthogonal, so m ~ r.
  core::RandomStream rng(1);
  std::vector<Vec3> f;
  for (int i = 0; i < 5000; ++i)
    f.push_back(2.0 * Vec3(rng.Normal(), rng.Normal(), rng.Normal()).normalized());
  const double m = MinimumExcitation(f);
  EXPECT_GT(m, 1.99);
  EXPECT_LE(m, 2.0 + 1e-12);
}

TEST(MinimumExcitation, IsInvariantToRotatingTheSignal) {
  core::RandomStream rng(2);
  std::vector<Vec3> f, g;
  const core::Mat3 R = core::Exp(Vec3(0.3, -1.1, 0.7));
  for (int i = 0; i < 50; ++i) {
    const Vec3 v(rng.Normal(), 0.3 * rng.Normal(), 0.1 * rng.Normal());
    f.push_back(v);
    g.push_back(R * v);
  }
  const double mf = MinimumExcitation(f), mg = MinimumExcitation(g);
  EXPECT_NEAR(mf, mg, 1e-9);  // the solver's tolerance, ~1e-12 relative, with margin
}

TEST(Excitation, SignalsFromGroundTruthRecoverAConstantTurnAndJerk) {
  // R = Exp(w t), V = j t^2 / 2: angular velocity w, zero angular acceleration and jerk, and a
  // linear jerk j (the second difference of V at uniform steps is exact for a quadratic).
  std::vector<core::NavState> truth;
  const Vec3 w(0.1, -0.2, 0.3), j(1.0, 2.0, -3.0);
  for (int k = 0; k < 50; ++k) {
    core::NavState x;
    x.t_ns = k * 2'500'000LL;
    const double t = k * 0.0025;
    x.R_sb = core::Exp(w * t);
    x.V_sb = 0.5 * j * t * t;
    truth.push_back(x);
  }
  const ExcitationSignals s = SignalsFromGroundTruth(truth);
  ASSERT_EQ(s.angular_velocity.size(), 49u);
  ASSERT_EQ(s.linear_jerk.size(), 48u);
  for (const Vec3& v : s.angular_velocity) EXPECT_LT((v - w).norm(), 1e-10);
  for (const Vec3& v : s.angular_acceleration) EXPECT_LT(v.norm(), 1e-6);
  for (const Vec3& v : s.linear_jerk) EXPECT_LT((v - j).norm(), 1e-6);
  const ExcitationReport report = AnalyzeExcitation(s, 0.05, 0.025);
  ASSERT_EQ(report.signals.size(), 4u);
  EXPECT_LT(report.signals[0].whole, 1e-6);  // a constant vector is a single line
  EXPECT_FALSE(report.signals[0].windows.empty());
  EXPECT_NE(report.ToJson().find("\"angular_jerk\""), std::string::npos);
}

}  // namespace
}  // namespace viomc::evaluation
