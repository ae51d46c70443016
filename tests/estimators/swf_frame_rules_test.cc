/// The smoother's keyframe and gate rules (estimators/swf/frame_rules.h) against what they are
/// defined to be, on cases built to tell a wrong variant apart.
#include "estimators/swf/frame_rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evaluation/chi_square.h"

namespace viomc::estimators::swf {
namespace {

using core::Vec3;

/// Points 2-8 m in front of the camera g_sc_p, in s.
std::vector<Vec3> PointsInFront(const core::Pose& g_sc_p, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-1.5, 1.5), z(2.0, 8.0);
  std::vector<Vec3> X_s;
  for (int i = 0; i < n; ++i) X_s.push_back(g_sc_p * Vec3(xy(rng), xy(rng), z(rng)));
  return X_s;
}

std::unordered_map<int64_t, core::Vec2> Sightings(const core::Pose& g_sc,
                                                  const std::vector<Vec3>& X_s,
                                                  const core::PinholeCamera& camera) {
  std::unordered_map<int64_t, core::Vec2> out;
  for (size_t i = 0; i < X_s.size(); ++i) out[i] = camera.Project(g_sc.Inverse() * X_s[i]);
  return out;
}

TEST(SwfFrameRules, ACameraThatOnlyRotatesHasNoParallax) {
  // The camera turns by ~14 deg about a tilted axis without moving: every bearing of p rotated by
  // R_np is exactly n's bearing, so the parallax is rounding only (~1e-12 px for pixels of ~300).
  // Rules out compensating with R_pn = R_np^T, which leaves ~2x the rotation's pixel motion
  // (tens of px here) and makes a turning camera keyframe.
  const core::PinholeCamera camera;
  const core::Pose g_sc_p{core::Exp(Vec3(0.1, -0.2, 0.05)), Vec3(1.0, 2.0, 0.5)};
  const core::Pose g_sc_n{g_sc_p.R * core::Exp(Vec3(0.05, 0.2, -0.12)), g_sc_p.T};
  const std::vector<Vec3> X_s = PointsInFront(g_sc_p, 40, 3);
  const KeyframeParallax k = MeanCompensatedParallax(g_sc_p, g_sc_n, Sightings(g_sc_p, X_s, camera),
                                                     Sightings(g_sc_n, X_s, camera), camera);
  EXPECT_EQ(k.shared, 40);
  EXPECT_LT(k.mean_px, 1e-9);
}

TEST(SwfFrameRules, ParallaxIsThatOfTheTranslationAlone) {
  // The camera turns and moves by 0.4 m: the compensated parallax of a point X_s is
  // |pi(R_sn^T (X_s - T_sn)) - pi(R_sn^T (X_s - T_sp))| (frame_rules.h), computed here from the
  // points, not from the pixels. Equal to rounding (1e-9 px). Rules out the inverse rotation and a
  // missing compensation (both off by px), and the sum not divided by the shared count.
  const core::PinholeCamera camera;
  const core::Pose g_sc_p{core::Exp(Vec3(-0.3, 0.1, 0.2)), Vec3(0.0, -1.0, 1.5)};
  const core::Pose g_sc_n{g_sc_p.R * core::Exp(Vec3(0.04, -0.15, 0.1)),
                          g_sc_p.T + Vec3(0.3, -0.2, 0.17)};
  const std::vector<Vec3> X_s = PointsInFront(g_sc_p, 30, 5);
  double expected = 0.0;
  int in_front = 0;
  for (const Vec3& X : X_s) {
    const Vec3 X_n = g_sc_n.R.transpose() * (X - g_sc_n.T);
    const Vec3 X_p_in_n = g_sc_n.R.transpose() * (X - g_sc_p.T);
    ASSERT_GT(X_n.z(), 0.0);
    ASSERT_GT(X_p_in_n.z(), 0.0);
    expected += (camera.Project(X_n) - camera.Project(X_p_in_n)).norm();
    ++in_front;
  }
  expected /= in_front;
  ASSERT_GT(expected, 5.0);  // the case has real parallax
  const KeyframeParallax k = MeanCompensatedParallax(g_sc_p, g_sc_n, Sightings(g_sc_p, X_s, camera),
                                                     Sightings(g_sc_n, X_s, camera), camera);
  EXPECT_EQ(k.shared, in_front);
  EXPECT_NEAR(k.mean_px, expected, 1e-9);
}

TEST(SwfFrameRules, OnlyTracksBothFramesSeeCount) {
  // Tracks 0-9 in p, 5-14 in n: 5 shared; with none shared the mean is 0, not NaN.
  const core::PinholeCamera camera;
  const core::Pose g_sc;
  std::unordered_map<int64_t, core::Vec2> p, n;
  for (int i = 0; i < 10; ++i) p[i] = core::Vec2(100.0 + i, 200.0);
  for (int i = 5; i < 15; ++i) n[i] = core::Vec2(103.0 + i, 204.0);
  const KeyframeParallax k = MeanCompensatedParallax(g_sc, g_sc, p, n, camera);
  EXPECT_EQ(k.shared, 5);
  EXPECT_NEAR(k.mean_px, 5.0, 1e-12);  // each shared track moved by (3, 4)
  const KeyframeParallax none = MeanCompensatedParallax(g_sc, g_sc, p, {}, camera);
  EXPECT_EQ(none.shared, 0);
  EXPECT_EQ(none.mean_px, 0.0);
}

TEST(SwfFrameRules, TheGateIsTheChiSquareTwoQuantile) {
  // Against the chi-square quantile of evaluation/ (incomplete gamma + bisection, an independent
  // computation) to its 1e-9 relative accuracy. Rules out -log(1 - p) without its 2 (half the
  // threshold: 5.81 for 11.62 at 0.997, so the smoother drops 5 % of good sightings instead of
  // 0.3 %) and the 1-dof or 3-dof quantile.
  for (double p : {0.9, 0.99, 0.997, 0.9999}) {
    const double q = evaluation::ChiSquareQuantile(p, 2);
    EXPECT_NEAR(SightingGate(p), q, 1e-9 * q) << "p = " << p;
  }
  // At the default 0.997: r^2 = 8 (about 2.8 sigma in one axis) passes, 12 does not.
  EXPECT_GT(SightingGate(0.997), 8.0);
  EXPECT_LT(SightingGate(0.997), 12.0);
  EXPECT_TRUE(std::isinf(SightingGate(1.0)));
}

}  // namespace
}  // namespace viomc::estimators::swf
