/// The joint insertion (estimators/ekf/feature_insertion.h, ekf_state.h InitializeLinear): its
/// covariance against the linear-Gaussian posterior and a Monte-Carlo of the same linearized
/// problem, and the Gauss-Newton estimate on noise-free sightings.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "core/random.h"
#include "estimators/ekf/ekf_measurement.h"
#include "estimators/ekf/ekf_state.h"
#include "estimators/ekf/feature_initializer.h"
#include "estimators/ekf/feature_insertion.h"
#include "tests/testing/random_values.h"

namespace viomc::estimators::ekf {
namespace {

using core::Vec3;
using testing::RandomVec3;

constexpr double kSigmaPx = 0.5;

/// A state with two past clones a metre apart and a generic correlated covariance (std about
/// 1e-2), a feature 4 m in front of the newest clone (the anchor), and its pixels at the current
/// pose and both clones.
struct Scene {
  EkfState state;
  core::PinholeCamera camera;
  Vec3 p;  ///< the feature in the anchor's camera
  std::vector<InsertionView> views;
  int anchor = 1;  ///< index in state.groups
};

Scene MakeScene(core::RandomStream* rng) {
  Scene s;
  s.camera = core::PinholeCamera{};
  s.state.imu.R_sb = core::Exp(RandomVec3(rng, 0.1));
  s.state.imu.T_sb = Vec3(1.0, 0.2, 0.0);
  s.state.g_bc = {core::Exp(RandomVec3(rng, 0.05)), RandomVec3(rng, 0.05)};
  for (int k = 0; k < 2; ++k) {
    Group g;
    g.id = k;
    g.frame = k;
    g.g_sb = {core::Exp(RandomVec3(rng, 0.1)), Vec3(-1.0 + k, 0.1 * k, 0.0)};
    s.state.groups.push_back(g);
  }
  Reindex(&s.state);
  const int n = s.state.Dim();
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = rng->Normal();
  }
  s.state.P = 1e-4 * (A * A.transpose()) / n + 1e-6 * Eigen::MatrixXd::Identity(n, n);
  s.p = Vec3(0.1, -0.05, std::log(4.0));
  const Group& anchor = s.state.groups[s.anchor];
  auto view = [&](const core::Pose& g_sb, int column) {
    core::Vec2 uv;
    EXPECT_TRUE(PredictFeature(s.p, anchor.g_sb, g_sb, s.state.g_bc, s.camera, &uv));
    s.views.push_back({g_sb, g_sb, column, uv});
  };
  view({s.state.imu.R_sb, s.state.imu.T_sb}, core::kRot);
  for (const Group& g : s.state.groups) view(g.g_sb, g.index);
  return s;
}

/// The scene's sightings linearized at the true feature (r is zero: noise-free pixels).
struct Linearized {
  Eigen::MatrixXd H_x;
  Eigen::Matrix<double, Eigen::Dynamic, 3> H_f;
  Eigen::VectorXd r;
};

Linearized Linearize(const Scene& s) {
  Linearized l;
  EXPECT_TRUE(LinearizeViews(s.views, s.state.groups[s.anchor], s.state.g_bc, s.camera, 0.1, s.p,
                             s.state.Dim(), false, &l.H_x, &l.H_f, &l.r));
  return l;
}

TEST(EkfInsertion, GaussNewtonFindsTheFeatureFromNoiseFreeSightings) {
  core::RandomStream rng(3);
  const Scene s = MakeScene(&rng);
  Vec3 p = s.p + Vec3(0.02, -0.01, 0.3);
  ASSERT_TRUE(
      RefineFeature(s.views, s.state.groups[s.anchor].g_sb, s.state.g_bc, s.camera, 0.1, &p));
  EXPECT_LT((p - s.p).norm(), 1e-9);
}

TEST(EkfInsertion, CovarianceIsTheLinearGaussianPosterior) {
  // With a prior N(0, P) on dx and none on df, the posterior of (dx, df) given
  // r = H_x dx + H_f df + n has information [P^-1 + H_x^T H_x / s^2, H_x^T H_f / s^2; ...,
  // H_f^T H_f / s^2] and mean Information^-1 H^T r / s^2.
  core::RandomStream rng(5);
  const Scene s = MakeScene(&rng);
  const int n = s.state.Dim();
  const Linearized l = Linearize(s);
  Eigen::VectorXd r(l.r.size());  // pure noise: the linearization point is the truth
  for (int i = 0; i < r.size(); ++i) r(i) = kSigmaPx * rng.Normal();
  const double s2 = kSigmaPx * kSigmaPx;
  const LinearInitialization init = InitializeLinear(s.state.P, l.H_x, l.H_f, r, s2);
  Eigen::MatrixXd H(r.size(), n + 3);
  H << l.H_x, l.H_f;
  Eigen::MatrixXd info = H.transpose() * H / s2;
  info.topLeftCorner(n, n) += s.state.P.inverse();
  const Eigen::MatrixXd posterior = info.inverse();
  const Eigen::VectorXd mean = posterior * H.transpose() * r / s2;
  EXPECT_EQ(init.dof, 2 * 3 - 3);
  // Conditioning: entries of P are ~1e-4 and the inverse goes through P^-1 (~1e6): 1e-9 relative.
  EXPECT_LT((init.P - posterior).norm(), 1e-9 * posterior.norm());
  EXPECT_LT((init.dx - mean).norm(), 1e-8 * mean.norm());
}

TEST(EkfInsertion, CovarianceMatchesAMonteCarloOfTheLinearizedProblem) {
  // Draw dx ~ N(0, P), a fixed df and pixel noise; r = H_x dx + H_f df + n. The errors
  // e = [dx; df] - (the insertion's correction) must have the insertion's covariance: with
  // P_out = L L^T, the whitened sample covariance L^-1 S L^-T is I up to sampling error (std
  // sqrt(2 / N) on the diagonal, 1 / sqrt(N) off it), and the gate's d^2 averages 2m - 3.
  core::RandomStream rng(7);
  const Scene s = MakeScene(&rng);
  const int n = s.state.Dim();
  const Linearized l = Linearize(s);
  const double s2 = kSigmaPx * kSigmaPx;
  const Eigen::MatrixXd L_prior = s.state.P.llt().matrixL();
  const Vec3 df(0.003, -0.002, 0.05);
  constexpr int kDraws = 20000;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n + 3, n + 3);
  double d2_sum = 0.0;
  Eigen::MatrixXd P_out;
  int dof = 0;
  for (int k = 0; k < kDraws; ++k) {
    Eigen::VectorXd z(n), noise(l.r.size());
    for (int i = 0; i < n; ++i) z(i) = rng.Normal();
    for (int i = 0; i < noise.size(); ++i) noise(i) = kSigmaPx * rng.Normal();
    const Eigen::VectorXd dx = L_prior * z;
    const Eigen::VectorXd r = l.H_x * dx + l.H_f * df + noise;
    const LinearInitialization init = InitializeLinear(s.state.P, l.H_x, l.H_f, r, s2);
    Eigen::VectorXd truth(n + 3);
    truth << dx, df;
    const Eigen::VectorXd e = truth - init.dx;
    S += e * e.transpose();
    d2_sum += init.d2;
    if (k == 0) {
      P_out = init.P;
      dof = init.dof;
    }
  }
  S /= kDraws;
  const Eigen::MatrixXd L = P_out.llt().matrixL();
  const Eigen::MatrixXd W = L.triangularView<Eigen::Lower>().solve(
                                L.triangularView<Eigen::Lower>().solve(S).transpose()) -
                            Eigen::MatrixXd::Identity(n + 3, n + 3);
  const double diagonal_bound = 5.0 * std::sqrt(2.0 / kDraws);
  const double off_bound = 5.0 / std::sqrt(double{kDraws});
  for (int i = 0; i < n + 3; ++i) {
    for (int j = 0; j < n + 3; ++j) {
      EXPECT_LT(std::abs(W(i, j)), i == j ? diagonal_bound : off_bound) << i << ", " << j;
    }
  }
  // The feature block itself, unwhitened: sample variance of the log depth within 5 sigma.
  const int w = n + 2;
  EXPECT_NEAR(S(w, w) / P_out(w, w), 1.0, diagonal_bound);
  EXPECT_NEAR(d2_sum / kDraws, dof, 5.0 * std::sqrt(2.0 * dof / kDraws));
}

}  // namespace
}  // namespace viomc::estimators::ekf
