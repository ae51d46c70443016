/// The linear prior: ceres::GradientChecker away from its linearization point, r0 at it.
#include "estimators/factors/prior_factor.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "core/random.h"
#include "estimators/factors/normal_equations.h"
#include "estimators/factors/pose_manifold.h"
#include "tests/estimators/factors/factor_testing.h"
#include "tests/testing/numeric_jacobian.h"

namespace viomc::estimators::factors {
namespace {

using testing::MatricesNear;

TEST(PriorFactor, PassesTheGradientChecker) {
  core::RandomStream rng(9);
  PoseManifold pose_manifold;
  auto pose0 = RandomPose(&rng), pose1 = RandomPose(&rng);
  double motion[9];
  for (double& v : motion) v = rng.Normal();
  const std::vector<Variable> vars = {
      {pose0.data(), 7, true}, {motion, 9, false}, {pose1.data(), 7, true}};
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(21, 21);
  const Eigen::VectorXd r0 = Eigen::VectorXd::Random(21);
  const PriorFactor prior(vars, J, r0);
  // Away from the linearization point, where Jr^-1 matters.
  double d[6] = {0.3, -0.2, 0.1, 0.5, 0.5, -0.5}, moved0[7], moved1[7];
  pose_manifold.Plus(pose0.data(), d, moved0);
  pose_manifold.Plus(pose1.data(), d, moved1);
  double moved_motion[9];
  for (int i = 0; i < 9; ++i) moved_motion[i] = motion[i] + 0.1 * i;
  EXPECT_TRUE(GradientsAgree(prior, {&pose_manifold, nullptr, &pose_manifold},
                             {moved0, moved_motion, moved1}, 1e-6));
  // At the linearization point the residual is r0.
  Eigen::VectorXd r(21);
  const double* at_x0[3] = {pose0.data(), motion, pose1.data()};
  ASSERT_TRUE(prior.Evaluate(at_x0, r.data(), nullptr));
  EXPECT_TRUE(MatricesNear(r, r0, 1e-14));
}

TEST(PriorFactor, FromNormalEquationsGivesThemBackAsASumOfTriangularPieces) {
  core::RandomStream rng(12);
  PoseManifold pose_manifold;
  auto pose0 = RandomPose(&rng), pose1 = RandomPose(&rng);
  double motion[9], landmark[3];
  for (double& v : motion) v = rng.Normal();
  for (double& v : landmark) v = rng.Normal();
  NormalEquations eq;
  eq.variables = {
      {pose0.data(), 7, true}, {motion, 9, false}, {pose1.data(), 7, true}, {landmark, 3, false}};
  eq.offsets = {0, 6, 15, 21};
  // Rank 20 of 24 (a semi-definite marginal: four columns of the motion are combinations of
  // the columns before them), variables on very different scales.
  Eigen::MatrixXd G(20, 24);
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 24; ++j) G(i, j) = rng.Normal() * (j < 6 ? 1e3 : 1.0);
  }
  for (int j = 11; j < 15; ++j) {
    G.col(j).setZero();
    for (int i = 0; i < 11; ++i) G.col(j) += rng.Normal() * G.col(i) * (i < 6 ? 1e-3 : 1.0);
  }
  Eigen::VectorXd e(20);
  for (int i = 0; i < 20; ++i) e(i) = rng.Normal();
  eq.H = G.transpose() * G;
  eq.b = G.transpose() * e;
  const auto prior = PriorFactor::FromNormalEquations(eq);
  ASSERT_EQ(prior->num_residuals(), 20);
  // J^T J = H and J^T r0 = b: the Jacobi-scaled factor's backward error, a few n eps, scaled back.
  const Eigen::MatrixXd& J = prior->J();
  const Eigen::VectorXd d = eq.H.diagonal().cwiseSqrt();
  const Eigen::MatrixXd scale = d * d.transpose();
  EXPECT_TRUE(
      MatricesNear((J.transpose() * J).cwiseQuotient(scale), eq.H.cwiseQuotient(scale), 1e-12));
  EXPECT_TRUE(
      MatricesNear((J.transpose() * prior->r0()).cwiseQuotient(d), eq.b.cwiseQuotient(d), 1e-10));
  // The pieces: the first reads every variable, the last only the landmark and the motion
  // (whose four dependent columns have no pivot, so every row reads them); their squared
  // residuals sum to the whole's away from x0.
  const auto pieces = prior->Pieces();
  ASSERT_GE(pieces.size(), 2u);
  EXPECT_EQ(pieces.front()->variables().size(), 4u);
  ASSERT_EQ(pieces.back()->variables().size(), 2u);
  EXPECT_EQ(pieces.back()->variables()[0].values, motion);
  EXPECT_EQ(pieces.back()->variables()[1].values, landmark);
  int rows = 0;
  for (const auto& piece : pieces) rows += piece->num_residuals();
  EXPECT_EQ(rows, 20);
  double d0[6] = {0.3, -0.2, 0.1, 0.5, 0.5, -0.5}, moved0[7], moved1[7];
  pose_manifold.Plus(pose0.data(), d0, moved0);
  pose_manifold.Plus(pose1.data(), d0, moved1);
  double moved_motion[9], moved_landmark[3];
  for (int i = 0; i < 9; ++i) moved_motion[i] = motion[i] + 0.1 * i;
  for (int i = 0; i < 3; ++i) moved_landmark[i] = landmark[i] - 0.2 * i;
  const double* at[4] = {moved0, moved_motion, moved1, moved_landmark};
  Eigen::VectorXd r(20);
  ASSERT_TRUE(prior->Evaluate(at, r.data(), nullptr));
  double sum = 0.0;
  for (const auto& piece : pieces) {
    std::vector<const double*> blocks;
    for (const Variable& v : piece->variables()) {
      for (size_t k = 0; k < 4; ++k) {
        if (eq.variables[k].values == v.values) blocks.push_back(at[k]);
      }
    }
    Eigen::VectorXd rp(piece->num_residuals());
    ASSERT_TRUE(piece->Evaluate(blocks.data(), rp.data(), nullptr));
    sum += rp.squaredNorm();
  }
  EXPECT_NEAR(sum, r.squaredNorm(), 1e-12 * r.squaredNorm());
}

}  // namespace
}  // namespace viomc::estimators::factors
