#include "core/imu_integration.h"

#include <gtest/gtest.h>

#include "tests/testing/rk4.h"

namespace viomc::core {
namespace {

using testing::Rk4;

TEST(IntegrateImuStep, MatchesFineRungeKutta) {
  const Vec3 g(0, 0, -9.81);
  Kinematics x0{Exp(Vec3(0.2, -0.4, 1.0)), Vec3(1, 2, 3), Vec3(-0.5, 0.3, 0.8)};
  // A long step with a fast turn makes every term of Jl and Gamma2 matter.
  for (const Vec3& w : {Vec3(0, 0, 0), Vec3(1e-4, 0, 0), Vec3(2.0, -1.0, 3.0)}) {
    const Vec3 a(0.4, -9.0, 12.0);
    const double dt = 0.5;
    const Kinematics exact = IntegrateImuStep(x0, w, a, dt, g);
    // 4000 substeps: RK4 error ~ (|w| h)^4 |a| dt ~ 1e-13.
    const Kinematics ref = Rk4(x0, w, a, dt, g, 4000);
    EXPECT_LT((exact.R_sb - ref.R_sb).norm(), 1e-11);
    EXPECT_LT((exact.V_sb - ref.V_sb).norm(), 1e-10);
    EXPECT_LT((exact.T_sb - ref.T_sb).norm(), 1e-10);
  }
}

TEST(IntegrateImuStep, ComposesOverSplitSteps) {
  // With constant inputs, one step of 2 dt equals two steps of dt (a semigroup).
  const Vec3 g(0, 0, -9.81), w(0.3, 0.1, -0.7), a(1.0, 2.0, 9.0);
  const Kinematics x0{Exp(Vec3(1, 0, 0)), Vec3::Zero(), Vec3(1, 0, 0)};
  const Kinematics one = IntegrateImuStep(x0, w, a, 0.2, g);
  const Kinematics two = IntegrateImuStep(IntegrateImuStep(x0, w, a, 0.1, g), w, a, 0.1, g);
  EXPECT_LT((one.R_sb - two.R_sb).norm(), 1e-15);
  EXPECT_LT((one.V_sb - two.V_sb).norm(), 1e-14);
  EXPECT_LT((one.T_sb - two.T_sb).norm(), 1e-14);
}

}  // namespace
}  // namespace viomc::core
