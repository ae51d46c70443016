#include "evaluation/alignment.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/random.h"

namespace viomc::evaluation {
namespace {

// Noise-free cases have an exact answer; the tolerances (1e-10) are a few hundred ulps of the
// O(10 m) coordinates, the rounding of sums over 50 points and of a 3x3 SVD.

std::vector<Vec3> RandomPoints(core::RandomStream* rng, int n) {
  std::vector<Vec3> X;
  for (int i = 0; i < n; ++i) {
    X.emplace_back(rng->Uniform(-5, 5), rng->Uniform(-5, 5), rng->Uniform(-2, 2));
  }
  return X;
}

std::vector<Vec3> Transform(const Similarity& S, const std::vector<Vec3>& X) {
  std::vector<Vec3> Y;
  for (const Vec3& x : X) Y.push_back(S * x);
  return Y;
}

Similarity Known(double scale) {
  Similarity S;
  S.R = core::Exp(Vec3(0.3, -0.7, 1.9));
  S.T = Vec3(4.0, -2.0, 0.5);
  S.scale = scale;
  return S;
}

TEST(AlignmentTest, UmeyamaRecoversARigidMotion) {
  core::RandomStream rng(7);
  const std::vector<Vec3> X_est = RandomPoints(&rng, 50);
  const Similarity truth = Known(1.0);
  Similarity S;
  ASSERT_TRUE(UmeyamaAlignment(X_est, Transform(truth, X_est), false, &S));
  EXPECT_LT((S.R - truth.R).norm(), 1e-10);
  EXPECT_LT((S.T - truth.T).norm(), 1e-10);
  EXPECT_EQ(S.scale, 1.0);
}

TEST(AlignmentTest, UmeyamaRecoversAScale) {
  core::RandomStream rng(8);
  const std::vector<Vec3> X_est = RandomPoints(&rng, 50);
  const Similarity truth = Known(0.37);
  Similarity S;
  ASSERT_TRUE(UmeyamaAlignment(X_est, Transform(truth, X_est), true, &S));
  EXPECT_NEAR(S.scale, 0.37, 1e-12);
  EXPECT_LT((S.R - truth.R).norm(), 1e-10);
  EXPECT_LT((S.T - truth.T).norm(), 1e-10);
}

TEST(AlignmentTest, UmeyamaReturnsARotationForAMirroredSet) {
  // A mirror image cannot be reached by a rotation: the det correction must keep det R = +1.
  core::RandomStream rng(9);
  const std::vector<Vec3> X_est = RandomPoints(&rng, 20);
  std::vector<Vec3> X_ref;
  for (const Vec3& x : X_est) X_ref.emplace_back(x.x(), x.y(), -x.z());
  Similarity S;
  ASSERT_TRUE(UmeyamaAlignment(X_est, X_ref, false, &S));
  EXPECT_NEAR(S.R.determinant(), 1.0, 1e-12);
  EXPECT_LT((S.R.transpose() * S.R - Mat3::Identity()).norm(), 1e-12);
}

TEST(AlignmentTest, DegenerateSetsAreRefused) {
  std::vector<Vec3> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(i, 2.0 * i, 0.0);
  Similarity S;
  std::string why;
  EXPECT_FALSE(UmeyamaAlignment(line, line, false, &S, &why));
  EXPECT_NE(why.find("degenerate"), std::string::npos);
  std::vector<Vec3> vertical;
  for (int i = 0; i < 10; ++i) vertical.emplace_back(1.0, 1.0, i);
  EXPECT_FALSE(PosYawAlignment(vertical, vertical, &S, &why));
  EXPECT_FALSE(UmeyamaAlignment({Vec3::Zero()}, {}, false, &S, &why));
}

TEST(AlignmentTest, PosYawRecoversYawAndTranslation) {
  core::RandomStream rng(10);
  const std::vector<Vec3> X_est = RandomPoints(&rng, 50);
  Similarity truth;
  truth.R = core::Exp(Vec3(0.0, 0.0, -2.5));
  truth.T = Vec3(1.0, 2.0, 3.0);
  Similarity S;
  ASSERT_TRUE(PosYawAlignment(X_est, Transform(truth, X_est), &S));
  EXPECT_LT((S.R - truth.R).norm(), 1e-10);
  EXPECT_LT((S.T - truth.T).norm(), 1e-10);
  // A yaw-only model cannot undo a roll: it stays a rotation about z.
  ASSERT_TRUE(PosYawAlignment(X_est, Transform(Known(1.0), X_est), &S));
  EXPECT_NEAR(S.R(2, 2), 1.0, 1e-12);
}

TEST(AlignmentTest, AlignUsesOnlyTheFirstN) {
  core::RandomStream rng(11);
  const std::vector<Vec3> X_est = RandomPoints(&rng, 40);
  const Similarity first = Known(1.0);
  std::vector<Vec3> X_ref = Transform(first, X_est);
  for (size_t i = 20; i < X_ref.size(); ++i) X_ref[i] += Vec3(0.0, 0.0, 10.0);  // a later jump
  AlignmentOptions options;
  options.mode = AlignmentMode::kSe3;
  options.n_align = 20;
  Similarity S;
  ASSERT_TRUE(Align(X_est, X_ref, options, &S));
  EXPECT_LT((S.T - first.T).norm(), 1e-10);
  options.n_align = -1;
  ASSERT_TRUE(Align(X_est, X_ref, options, &S));
  EXPECT_GT((S.T - first.T).norm(), 1.0);
  options.mode = AlignmentMode::kNone;
  ASSERT_TRUE(Align(X_est, X_ref, options, &S));
  EXPECT_EQ(S.R, Mat3::Identity());
  options.n_align = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
}

TEST(AlignmentTest, NamesRoundTrip) {
  for (AlignmentMode m :
       {AlignmentMode::kNone, AlignmentMode::kSe3, AlignmentMode::kSim3, AlignmentMode::kPosYaw}) {
    AlignmentMode parsed = AlignmentMode::kNone;
    ASSERT_TRUE(ParseAlignmentMode(AlignmentName(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  AlignmentMode unchanged = AlignmentMode::kSim3;
  EXPECT_FALSE(ParseAlignmentMode("SE3", &unchanged));
  EXPECT_EQ(unchanged, AlignmentMode::kSim3);
}

/// sum |X_ref,i - S X_est,i|^2, the cost Umeyama minimizes.
double AlignmentCost(const Similarity& S, const std::vector<Vec3>& X_est,
                     const std::vector<Vec3>& X_ref) {
  double cost = 0.0;
  for (size_t i = 0; i < X_est.size(); ++i) cost += (X_ref[i] - S * X_est[i]).squaredNorm();
  return cost;
}

/// S with R <- R Exp(d), scale <- scale (1 + ds), and the translation re-optimized for them.
Similarity Perturbed(const Similarity& S, const Vec3& d, double ds, const std::vector<Vec3>& X_est,
                     const std::vector<Vec3>& X_ref) {
  Similarity P = S;
  P.R = S.R * core::Exp(d);
  P.scale = S.scale * (1.0 + ds);
  Vec3 mu_est = Vec3::Zero(), mu_ref = Vec3::Zero();
  for (size_t i = 0; i < X_est.size(); ++i) {
    mu_est += X_est[i] / X_est.size();
    mu_ref += X_ref[i] / X_ref.size();
  }
  P.T = mu_ref - P.scale * (P.R * mu_est);
  return P;
}

TEST(AlignmentTest, MirroredPointsGiveTheBestProperRotation) {
  // X_ref is a reflection (z -> -z) of an anisotropic X_est, rotated, shifted and scaled by 1.7,
  // plus noise: the best orthogonal map is a reflection. Umeyama must return a proper rotation
  // (det +1) that is optimal among rotations: no small rotation (or, with scale, no small scale
  // change) about the result lowers the cost. The singular values of C are distinct (spreads 3,
  // 1.5, 0.4), so the optimum is strict and a rotation by 1e-3 rad raises the cost by
  // ~ 1e-6 (d_i + d_j) n (seen: >= 1.7e-4), far above the rounding of the cost
  // (~ n eps cost ~ 1e-12 for a cost ~ 3e2).
  // Rules out: no reflection fix (det -1); flipping the sign of the largest or middle singular
  // direction instead of the smallest (a proper rotation but a saddle of the cost); and the Sim(3)
  // scale trace(D) / sigma2 instead of trace(D W) / sigma2 (not stationary in the scale).
  core::RandomStream rng(17);
  std::vector<Vec3> X_est, X_ref;
  const Similarity S = Known(1.7);
  for (int i = 0; i < 40; ++i) {
    const Vec3 x(3.0 * rng.Normal(), 1.5 * rng.Normal(), 0.4 * rng.Normal());
    X_est.push_back(x);
    X_ref.push_back(S * Vec3(x.x(), x.y(), -x.z()) +
                    0.05 * Vec3(rng.Normal(), rng.Normal(), rng.Normal()));
  }
  for (bool with_scale : {false, true}) {
    Similarity result;
    ASSERT_TRUE(UmeyamaAlignment(X_est, X_ref, with_scale, &result));
    EXPECT_NEAR(result.R.determinant(), 1.0, 1e-12) << "with_scale " << with_scale;
    EXPECT_LT((result.R.transpose() * result.R - Mat3::Identity()).norm(), 1e-12);
    const double cost = AlignmentCost(result, X_est, X_ref);
    std::vector<Vec3> directions = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    for (int k = 0; k < 20; ++k)
      directions.push_back(Vec3(rng.Normal(), rng.Normal(), rng.Normal()).normalized());
    double smallest_rise = std::numeric_limits<double>::infinity();
    for (const Vec3& u : directions) {
      for (double sign : {-1.0, 1.0}) {
        const Similarity moved = Perturbed(result, 1e-3 * sign * u, 0.0, X_est, X_ref);
        const double rise = AlignmentCost(moved, X_est, X_ref) - cost;
        smallest_rise = std::min(smallest_rise, rise);
        EXPECT_GT(rise, 0.0) << "with_scale " << with_scale << ": rotating by "
                             << (1e-3 * sign * u).transpose() << " lowers the cost " << cost
                             << " by " << -rise;
      }
    }
    std::printf("with_scale %d: cost %.6g, smallest rise under a 1e-3 rad rotation %.3g\n",
                with_scale, cost, smallest_rise);
    if (with_scale) {
      for (double ds : {-1e-3, 1e-3}) {
        const double rise =
            AlignmentCost(Perturbed(result, Vec3::Zero(), ds, X_est, X_ref), X_est, X_ref) - cost;
        EXPECT_GT(rise, 0.0) << "scaling by 1 + " << ds << " lowers the cost " << cost << " by "
                             << -rise;
      }
    }
  }
}

}  // namespace
}  // namespace viomc::evaluation
