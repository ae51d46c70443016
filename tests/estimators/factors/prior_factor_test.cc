/// The linear prior: ceres::GradientChecker away from its linearization point, r0 at it.
#include "estimators/factors/prior_factor.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "core/random.h"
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

}  // namespace
}  // namespace viomc::estimators::factors
