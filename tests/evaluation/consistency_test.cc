#include "evaluation/consistency.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "core/random.h"
#include "core/so3.h"
#include "evaluation/chi_square.h"

namespace viomc::evaluation {
namespace {

using core::Vec3;

/// A random symmetric positive definite matrix with standard deviations from 0.01 to 0.5.
template <int N>
Eigen::Matrix<double, N, N> RandomCovariance(core::RandomStream* rng) {
  Eigen::Matrix<double, N, N> A;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) A(i, j) = rng->Normal();
  }
  Eigen::Matrix<double, N, 1> s;
  for (int i = 0; i < N; ++i) s(i) = rng->Uniform(0.01, 0.5);
  // Correlated but well conditioned: D (I + 0.3 A A^T / N) D.
  const Eigen::Matrix<double, N, N> C =
      Eigen::Matrix<double, N, N>::Identity() + 0.3 * A * A.transpose() / N;
  return s.asDiagonal() * C * s.asDiagonal();
}

template <int N>
Eigen::Matrix<double, N, 1> Draw(const Eigen::Matrix<double, N, N>& L, core::RandomStream* rng) {
  Eigen::Matrix<double, N, 1> z;
  for (int i = 0; i < N; ++i) z(i) = rng->Normal();
  return L * z;
}

/// A truth and an estimate whose StateError is exactly e (|e_rot| < pi).
void MakePair(const Vec9& e, core::NavState* truth, core::NavState* estimate) {
  truth->R_sb = core::Exp(Vec3(0.4, -1.1, 2.0));
  truth->T_sb = Vec3(3.0, -1.0, 0.5);
  truth->V_sb = Vec3(0.2, 0.1, -0.3);
  *estimate = *truth;
  estimate->R_sb = truth->R_sb * core::Exp(e.segment<3>(0));
  estimate->T_sb += e.segment<3>(3);
  estimate->V_sb += e.segment<3>(6);
}

TEST(ConsistencyTest, StateErrorBlocks) {
  Vec9 e;
  e << 0.01, -0.02, 0.03, 1.0, 2.0, 3.0, -0.5, 0.25, 0.125;
  core::NavState truth, estimate;
  MakePair(e, &truth, &estimate);
  EXPECT_LT((StateError(truth, estimate) - e).norm(), 1e-12);
}

TEST(ConsistencyTest, NeesOfAConsistentGaussianIsInItsBand) {
  // e ~ N(0, P) with P the estimator's own covariance: each NEES is chi-square(6) / (9), so the
  // average over N = 2000 draws must fall in the 99% band of AverageNeesBand (the band is the
  // exact distribution of the average; a fixed seed makes the check deterministic).
  core::RandomStream rng(5, "nees");
  const core::NavCovariance P = RandomCovariance<15>(&rng);
  const Eigen::Matrix<double, 15, 15> L = P.llt().matrixL();
  const int trials = 2000;
  double sum_pose = 0.0, sum_state = 0.0;
  for (int n = 0; n < trials; ++n) {
    const Eigen::Matrix<double, 15, 1> d = Draw<15>(L, &rng);
    core::NavEstimate estimate;
    core::NavState truth;
    MakePair(d.head<9>(), &truth, &estimate.x);
    estimate.P = P;
    const Nees nees = ComputeNees(truth, estimate);
    sum_pose += nees.pose;
    sum_state += nees.state;
  }
  const ChiSquareBand band6 = AverageNeesBand(6, trials, 0.99);
  const ChiSquareBand band9 = AverageNeesBand(9, trials, 0.99);
  EXPECT_GT(sum_pose / trials, band6.lower);
  EXPECT_LT(sum_pose / trials, band6.upper);
  EXPECT_GT(sum_state / trials, band9.lower);
  EXPECT_LT(sum_state / trials, band9.upper);
}

TEST(ConsistencyTest, NeesIsNanForABadCovariance) {
  core::NavEstimate estimate;
  core::NavState truth;
  estimate.P = core::NavCovariance::Identity();
  estimate.P(4, 4) = -1.0;
  const Nees nees = ComputeNees(truth, estimate);
  EXPECT_TRUE(std::isnan(nees.pose));
  EXPECT_TRUE(std::isnan(nees.state));
  estimate.P = core::NavCovariance::Identity();
  estimate.P(7, 7) = 0.0;  // velocity block singular: the pose NEES is still defined
  const Nees partial = ComputeNees(truth, estimate);
  EXPECT_EQ(partial.pose, 0.0);
  EXPECT_TRUE(std::isnan(partial.state));
  // A hand case: P = diag(4), e = (2, 0, ...): e^T P^-1 e = 1.
  EXPECT_NEAR(MahalanobisSquared(Eigen::Vector2d(2.0, 0.0), 4.0 * Eigen::Matrix2d::Identity()), 1.0,
              1e-15);
}

TEST(ConsistencyTest, SampleCovarianceOfKnownGaussian) {
  // Draws e ~ N(0, Sigma) (zero mean, so the paper's uncentered estimator is unbiased). For each
  // entry, Var(e_a e_b) = Sigma_aa Sigma_bb + Sigma_ab^2 (Isserlis), so the standard error of the
  // estimate over N trials is sqrt((Sigma_aa Sigma_bb + Sigma_ab^2) / N) (times N/(N-1) ~ 1).
  // Each of the 81 entries of each of 3 frames must be within 5 standard errors (a fixed seed;
  // the chance that a right estimator exceeds 5 SE somewhere among 243 entries is ~1e-4).
  core::RandomStream rng(6, "covariance");
  const Mat9 Sigma = RandomCovariance<9>(&rng);
  const Mat9 L = Sigma.llt().matrixL();
  const int trials = 4000;
  ErrorMomentSums sums;
  for (int n = 0; n < trials; ++n) {
    sums.Add({Draw<9>(L, &rng), Draw<9>(L, &rng), Draw<9>(L, &rng)});
  }
  ASSERT_EQ(sums.frames(), 3u);
  for (size_t t = 0; t < 3; ++t) {
    EXPECT_EQ(sums.count[t], trials);
    const Mat9 estimate = sums.Covariance(t);
    for (int a = 0; a < 9; ++a) {
      for (int b = 0; b < 9; ++b) {
        const double se =
            std::sqrt((Sigma(a, a) * Sigma(b, b) + Sigma(a, b) * Sigma(a, b)) / trials);
        EXPECT_NEAR(estimate(a, b), Sigma(a, b), 5.0 * se) << t << " " << a << " " << b;
      }
    }
  }
  // The mean over frames has 3x the samples: within 5 SE / sqrt(3) entry by entry.
  const Mat9 mean = sums.MeanSampleCovariance();
  for (int a = 0; a < 9; ++a) {
    for (int b = 0; b < 9; ++b) {
      const double se =
          std::sqrt((Sigma(a, a) * Sigma(b, b) + Sigma(a, b) * Sigma(a, b)) / (3.0 * trials));
      EXPECT_NEAR(mean(a, b), Sigma(a, b), 5.0 * se);
    }
  }
}

TEST(ConsistencyTest, HandCheckedCovarianceAndNorms) {
  // Two trials, e1 = x, e2 = y unit vectors: S = diag(1, 1, 0...), N - 1 = 1, ||Sigma||_F = sqrt 2.
  ErrorMomentSums sums;
  sums.Add({Vec9::Unit(0), Vec9::Unit(0)});
  sums.Add({Vec9::Unit(1)});
  const Mat9 Sigma0 = sums.Covariance(0);
  EXPECT_EQ(Sigma0(0, 0), 1.0);
  EXPECT_EQ(Sigma0(1, 1), 1.0);
  EXPECT_EQ(Sigma0.sum(), 2.0);
  const std::vector<double> norms = sums.FrobeniusNorms();
  ASSERT_EQ(norms.size(), 2u);
  EXPECT_NEAR(norms[0], std::sqrt(2.0), 1e-15);
  EXPECT_TRUE(std::isnan(norms[1]));  // only one trial reached frame 1
  EXPECT_TRUE(std::isnan(sums.Covariance(1)(0, 0)));
  EXPECT_EQ(sums.MeanSampleCovariance(), Sigma0);  // frame 1 does not count
}

TEST(ConsistencyTest, MergeEqualsTheUnsplitSum) {
  // Trials of different lengths split into two shards. Each shard's sums hold a subset of the
  // same products; adding them reorders floating-point additions only, so they agree to a few
  // ulps of the sums (1e-12 relative), and the counts exactly.
  core::RandomStream rng(12, "merge");
  std::vector<std::vector<Vec9>> trials;
  for (int n = 0; n < 30; ++n) {
    std::vector<Vec9> errors(5 + n % 7);
    for (auto& e : errors) {
      for (int i = 0; i < 9; ++i) e(i) = rng.Normal();
    }
    trials.push_back(errors);
  }
  ErrorMomentSums all, first, second;
  for (size_t n = 0; n < trials.size(); ++n) {
    all.Add(trials[n]);
    (n % 3 == 0 ? first : second).Add(trials[n]);
  }
  first.Merge(second);
  ASSERT_EQ(first.frames(), all.frames());
  for (size_t t = 0; t < all.frames(); ++t) {
    EXPECT_EQ(first.count[t], all.count[t]);
    EXPECT_LT((first.sum_eeT[t] - all.sum_eeT[t]).norm(), 1e-12 * all.sum_eeT[t].norm());
  }
  NeesSums nees_all, nees_a, nees_b;
  nees_all.Add({{6.0, 9.0}, {5.0, 8.0}});
  nees_a.Add({{6.0, 9.0}, {5.0, 8.0}});
  nees_all.Add({{4.0, 7.0}, {std::nan(""), 1.0}});
  nees_b.Add({{4.0, 7.0}, {std::nan(""), 1.0}});
  nees_a.Merge(nees_b);
  EXPECT_EQ(nees_a.count, nees_all.count);
  EXPECT_EQ(nees_a.Average(0).pose, 5.0);
  EXPECT_EQ(nees_a.Average(1).state, 8.0);  // the NaN trial is skipped
}

TEST(ConsistencyTest, MahalanobisOfACorrelatedBadlyScaledCovarianceIsTheClosedForm) {
  // P = D C D with standard deviations 1e-3, 1, 1e2 and correlations 0.95, -0.9, -0.8: every
  // term of e^T P^-1 e matters. The reference is the explicit inverse adj(P) / det(P) in long
  // double, independent of any factorization. The Cholesky route is backward stable: its
  // relative error is ~ n eps cond(C) ~ 1e-13 here (scaling by D does not enter), so 1e-10.
  // Rules out: solving with L^T (matrixU) instead of L, which gives e^T (L^T L)^-1 e; using the
  // diagonal of P only (sum e_i^2 / P_ii); dropping an off-diagonal term of P or of the solve;
  // and returning |L^-1 e| unsquared. Each differs from the closed form by more than 10 %.
  const Eigen::Vector3d sd(1e-3, 1.0, 1e2);
  Eigen::Matrix3d C;
  C << 1.0, 0.95, -0.9, 0.95, 1.0, -0.8, -0.9, -0.8, 1.0;
  const Eigen::Matrix3d P = sd.asDiagonal() * C * sd.asDiagonal();
  const Eigen::Vector3d e(2e-3, -0.5, 30.0);
  using Ld = long double;
  auto p = [&](int i, int j) { return static_cast<Ld>(P(i, j)); };
  auto cofactor = [&](int i, int j) {  // of entry (i, j); P is symmetric
    const int r0 = (i + 1) % 3, r1 = (i + 2) % 3, c0 = (j + 1) % 3, c1 = (j + 2) % 3;
    return p(r0, c0) * p(r1, c1) - p(r0, c1) * p(r1, c0);
  };
  const Ld det = p(0, 0) * cofactor(0, 0) + p(0, 1) * cofactor(0, 1) + p(0, 2) * cofactor(0, 2);
  Ld quadratic = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) quadratic += static_cast<Ld>(e(i)) * cofactor(j, i) * e(j);
  }
  const double expected = static_cast<double>(quadratic / det);
  EXPECT_NEAR(MahalanobisSquared(e, P), expected, 1e-10 * expected);
  // The wrong variants really are far (so the test tells them apart).
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  EXPECT_GT(std::abs(llt.matrixU().solve(e).squaredNorm() - expected), 0.1 * expected);
  EXPECT_GT(std::abs((e.array().square() / P.diagonal().array()).sum() - expected), 0.1 * expected);
}

TEST(ConsistencyTest, NeesBlocksAreTheFullQuadraticFormsOfThePoseAndStateBlocks) {
  // A strongly correlated 15x15 covariance whose scales span 1e-4 .. 1 (rad, m, m/s, biases):
  // NEES_pose and NEES_state against a full-pivot LU solve of the 6x6 and 9x9 blocks.
  // Rules out: the wrong blocks (e.g. P[3:9] or including the biases), a diagonal-only or
  // dropped-correlation solve, and swapping the pose and state values. The LU and Cholesky
  // routes agree to ~ n eps cond ~ 1e-11 relative here; 1e-9 is used.
  core::RandomStream rng(21);
  Eigen::Matrix<double, 15, 15> A;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) A(i, j) = rng.Normal();
  }
  Eigen::Matrix<double, 15, 1> sd;
  for (int i = 0; i < 15; ++i) sd(i) = std::pow(10.0, -4.0 + 4.0 * i / 14.0);
  const Eigen::Matrix<double, 15, 15> C =
      0.05 * Eigen::Matrix<double, 15, 15>::Identity() + A * A.transpose() / 15.0;
  core::NavEstimate estimate;
  estimate.P = sd.asDiagonal() * C * sd.asDiagonal();
  Vec9 e;
  for (int i = 0; i < 9; ++i) e(i) = sd(i) * rng.Normal();
  core::NavState truth;
  MakePair(e, &truth, &estimate.x);
  const Vec9 e_used = StateError(truth, estimate.x);  // e to rounding
  const Eigen::Matrix<double, 6, 6> P6 = estimate.P.topLeftCorner<6, 6>();
  const Mat9 P9 = estimate.P.topLeftCorner<9, 9>();
  const double pose = e_used.head<6>().dot(P6.fullPivLu().solve(e_used.head<6>()));
  const double state = e_used.dot(P9.fullPivLu().solve(e_used));
  const Nees nees = ComputeNees(truth, estimate);
  EXPECT_NEAR(nees.pose, pose, 1e-9 * pose);
  EXPECT_NEAR(nees.state, state, 1e-9 * state);
  const double diagonal_only = (e_used.array().square() / P9.diagonal().array()).sum();
  EXPECT_GT(std::abs(diagonal_only - state), 0.1 * state);
}

TEST(ConsistencyTest, BlockNeesSplitsTheRotationInTheWorldFrame) {
  // The estimate's body is turned 90 deg about z of s, and its rotation covariance is diagonal
  // (a, b, c) in the body: in s it is diag(b, a, c), so an error of body x (s y) is weighed by a
  // in the roll/pitch NEES; the yaw NEES is the s-z component alone. Position and velocity are
  // their 3x3 quadratic forms. A body-frame split (or R^T for R) would give e_x^2 / b instead.
  core::NavEstimate estimate;
  estimate.x.R_sb = core::Exp(Vec3(0, 0, M_PI / 2));
  estimate.P = core::NavCovariance::Identity();
  const double a = 4e-6, b = 1e-6, c = 9e-6;
  estimate.P.topLeftCorner<3, 3>() = Vec3(a, b, c).asDiagonal();
  estimate.P.block<3, 3>(3, 3) << 4, 1, 0, 1, 2, 0, 0, 0, 1;
  estimate.P.block<3, 3>(6, 6) = 0.25 * core::Mat3::Identity();
  Vec9 e;
  e << 2e-3, 0, 3e-3, 1, 0, 1, 0.5, 0, 0;
  core::NavState truth = estimate.x;  // R_hat = R Exp(e_theta), T_hat = T + e_T, V_hat = V + e_V
  truth.R_sb = estimate.x.R_sb * core::Exp(-e.head<3>());
  truth.T_sb = estimate.x.T_sb - e.segment<3>(3);
  truth.V_sb = estimate.x.V_sb - e.segment<3>(6);
  const Nees nees = ComputeNees(truth, estimate);
  EXPECT_NEAR(nees.roll_pitch, 4e-6 / a, 1e-9);
  EXPECT_NEAR(nees.yaw, 9e-6 / c, 1e-9);
  // [1 0 1] [4 1 0; 1 2 0; 0 0 1]^-1 [1 0 1]^T = 2/7 + 1.
  EXPECT_NEAR(nees.position, 2.0 / 7.0 + 1.0, 1e-9);
  EXPECT_NEAR(nees.velocity, 1.0, 1e-9);
}

}  // namespace
}  // namespace viomc::evaluation
