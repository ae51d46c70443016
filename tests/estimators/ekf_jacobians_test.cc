/// Numeric-derivative checks of the EKF's analytic Jacobians: the IMU transition and the feature
/// measurement (pose, extrinsics, group, feature).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/imu_integration.h"
#include "core/random.h"
#include "estimators/ekf/ekf_measurement.h"
#include "estimators/ekf/ekf_propagator.h"
#include "estimators/ekf/ekf_state.h"
#include "estimators/ekf/feature_initializer.h"
#include "tests/testing/numeric_jacobian.h"

namespace viomc::estimators::ekf {
namespace {

using core::Mat3;
using core::Vec3;
using testing::MatricesNear;
using testing::NumericJacobian;

/// The error state of `x` relative to `x0`: (Log(R0^T R), T - T0, V - V0, b_g - b_g0, b_a - b_a0).
Eigen::VectorXd ErrorOf(const core::NavState& x0, const core::NavState& x) {
  Eigen::VectorXd e(15);
  e << core::Log(x0.R_sb.transpose() * x.R_sb), x.T_sb - x0.T_sb, x.V_sb - x0.V_sb, x.b_g - x0.b_g,
      x.b_a - x0.b_a;
  return e;
}

core::NavState Perturbed(core::NavState x, const Eigen::VectorXd& d) {
  x.R_sb = x.R_sb * core::Exp(d.segment<3>(0));
  x.T_sb += d.segment<3>(3);
  x.V_sb += d.segment<3>(6);
  x.b_g += d.segment<3>(9);
  x.b_a += d.segment<3>(12);
  return x;
}

/// A random state and IMU sample: generic attitude, position and velocity, small biases, a fast
/// turn (~2 rad/s per axis) and a specific force near gravity.
void RandomStateAndSample(core::RandomStream* rng, core::NavState* x, core::ImuSample* s) {
  x->R_sb = core::Exp(Vec3(rng->Normal(), rng->Normal(), rng->Normal()));
  x->T_sb = Vec3(rng->Normal(), rng->Normal(), rng->Normal());
  x->V_sb = Vec3(rng->Normal(), rng->Normal(), rng->Normal());
  x->b_g = 0.01 * Vec3(rng->Normal(), rng->Normal(), rng->Normal());
  x->b_a = 0.1 * Vec3(rng->Normal(), rng->Normal(), rng->Normal());
  s->gyro = 2.0 * Vec3(rng->Normal(), rng->Normal(), rng->Normal());
  s->accel = Vec3(0, 0, 9.81) + 3.0 * Vec3(rng->Normal(), rng->Normal(), rng->Normal());
}

TEST(EkfPropagator, TransitionMatchesNumericJacobianOfTheIntegrator) {
  core::RandomStream rng(1);
  for (double dt : {0.0025, 0.05}) {
    for (int trial = 0; trial < 5; ++trial) {
      core::NavState x0;
      core::ImuSample s;
      RandomStateAndSample(&rng, &x0, &s);
      const Vec3 g(0, 0, -9.81);
      core::NavState x1 = x0;
      const ImuTransition tr = PropagateImu(&x1, s, dt, g, core::ImuNoiseDensities{});
      auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        core::NavState x = Perturbed(x0, d);
        PropagateImu(&x, s, dt, g, core::ImuNoiseDensities{});
        return ErrorOf(x1, x);
      };
      EXPECT_TRUE(MatricesNear(tr.Phi, NumericJacobian(f, Eigen::VectorXd::Zero(15)), 1e-7))
          << "dt " << dt;
    }
  }
}

TEST(EkfPropagator, FirstEstimateTransitionMapsTheYawDirectionExactly) {
  // ekf_propagator.h: from a first estimate x0' (a corrected start x0 moved by ~1e-2), the FEJ
  // rotation columns send the yaw direction about gravity at x0',
  // (R0'^T e_g, e_g x T0', e_g x V0'), to the one at the end x1 to rounding, which the
  // current-point transition does not (its error is of the order of the correction); and with
  // x0' = x0 they are the current-point blocks (the numeric Jacobian above).
  core::RandomStream rng(3);
  const Vec3 g(0, 0, -9.81), e_g = -g.normalized();
  auto yaw = [&](const core::Kinematics& x) {
    Eigen::Matrix<double, 15, 1> n = Eigen::Matrix<double, 15, 1>::Zero();
    n << x.R_sb.transpose() * e_g, e_g.cross(x.T_sb), e_g.cross(x.V_sb), Vec3::Zero(), Vec3::Zero();
    return n;
  };
  for (int trial = 0; trial < 5; ++trial) {
    core::NavState x0;
    core::ImuSample s;
    RandomStateAndSample(&rng, &x0, &s);
    const double dt = 0.0025;
    Eigen::VectorXd d(15);
    for (int i = 0; i < 15; ++i) d(i) = 1e-2 * rng.Normal();
    const core::NavState x_fej = Perturbed(x0, d);
    const core::Kinematics fej{x_fej.R_sb, x_fej.T_sb, x_fej.V_sb};
    core::NavState x1 = x0, x1_current = x0, x1_same = x0;
    const ImuTransition tr = PropagateImu(&x1, s, dt, g, core::ImuNoiseDensities{}, &fej);
    const ImuTransition current = PropagateImu(&x1_current, s, dt, g, core::ImuNoiseDensities{});
    const core::Kinematics start{x0.R_sb, x0.T_sb, x0.V_sb};
    const ImuTransition same = PropagateImu(&x1_same, s, dt, g, core::ImuNoiseDensities{}, &start);
    const auto n1 = yaw({x1.R_sb, x1.T_sb, x1.V_sb});
    EXPECT_LT((tr.Phi * yaw(fej) - n1).norm(), 1e-12 * n1.norm());
    EXPECT_GT((current.Phi * yaw(fej) - n1).norm(), 1e-6 * n1.norm());
    EXPECT_TRUE(MatricesNear(same.Phi, current.Phi, 1e-12));
    EXPECT_TRUE(MatricesNear(tr.Q, current.Q, 0.0));  // the noise columns are not changed
  }
}

TEST(EkfPropagator, NoiseIsTheDiscretizedDensities) {
  // With identity rotation, zero rate and no gyro noise (which would tilt the specific force),
  // accelerometer white noise of variance s^2/dt held over dt moves V by n dt and T by n dt^2/2:
  // Var(dV) = s_a^2 dt, Var(dT) = s_a^2 dt^3 / 4; the bias walk adds s_b^2 dt.
  core::NavState x;
  core::ImuSample s;
  s.accel = Vec3(0, 0, 9.81);
  core::ImuNoiseDensities noise;
  noise.gyroscope_noise_density = 0.0;
  const double dt = 0.0025;
  const ImuTransition tr = PropagateImu(&x, s, dt, Vec3(0, 0, -9.81), noise);
  const double sa2 = noise.accelerometer_noise_density * noise.accelerometer_noise_density;
  EXPECT_NEAR(tr.Q(6, 6), sa2 * dt, 1e-12 * sa2 * dt);
  EXPECT_NEAR(tr.Q(3, 3), sa2 * dt * dt * dt / 4.0, 1e-12 * sa2 * dt * dt * dt);
  EXPECT_NEAR(tr.Q(12, 12), noise.accelerometer_random_walk * noise.accelerometer_random_walk * dt,
              1e-20);
  EXPECT_EQ(tr.Q(9, 0), 0.0);  // white noise never moves the bias states
  EXPECT_TRUE(tr.Q.isApprox(tr.Q.transpose()));
}

TEST(EkfPropagator, FullNoiseCovarianceIsTheInputNoiseMappedThroughTheStep) {
  // Derived without Phi: a white-noise sample n held over the tick is an error in the IMU input,
  // so its effect on the state after the step is (d x' / d input) n, with d x' / d input taken
  // numerically from the propagated state (error coordinates of ErrorOf). The simulator draws
  // each sample's noise with variance density^2 / dt per axis, and the bias random walk over the
  // tick has variance density^2 dt; biases are held during the tick. So
  //   Q = J_g J_g^T s_g^2 / dt + J_a J_a^T s_a^2 / dt + diag(0, 0, 0, s_bg^2 dt, s_ba^2 dt).
  // All four densities nonzero, a rotating body: every block of Q is checked, each 3x3 block
  // relative to its own largest expected entry (blocks span 10 orders of magnitude).
  // Tolerance: T = 0 keeps the rounding of the propagated state at ~eps |T'| ~ 1e-19; over the
  // step h = 1e-4 that is ~1e-15 against entries >= ~1e-8 of J, and the truncation error
  // ~ (h dt)^2 relative is negligible, so a right Q agrees to ~1e-8 block-relative; 1e-6 is used.
  // Rules out: a missing or extra dt in either white-noise variance (a factor dt = 2.5e-3 or
  // 1e-2 in the theta, T, V blocks and their cross terms), a missing or extra dt in either random
  // walk (the bias blocks), swapped gyro/accel densities, white noise written into the bias
  // blocks, and dropped cross blocks between theta, T and V.
  core::RandomStream rng(3);
  // Densities in the struct's order: accelerometer and gyroscope white noise, then their walks.
  const core::ImuNoiseDensities noise{3e-3, 2e-4, 6e-4, 4e-5};
  const Vec3 g(0, 0, -9.81);
  for (double dt : {0.0025, 0.01}) {
    core::NavState x0;
    core::ImuSample s;
    RandomStateAndSample(&rng, &x0, &s);
    x0.T_sb.setZero();  // keeps the rounding of T' small (see above)
    core::NavState x1 = x0;
    const ImuTransition tr = PropagateImu(&x1, s, dt, g, noise);
    auto after = [&](const Vec3& d_gyro, const Vec3& d_accel) -> Eigen::VectorXd {
      core::NavState x = x0;
      core::ImuSample noisy = s;
      noisy.gyro += d_gyro;
      noisy.accel += d_accel;
      PropagateImu(&x, noisy, dt, g, noise);
      return ErrorOf(x1, x);
    };
    const Eigen::VectorXd z3 = Eigen::VectorXd::Zero(3);
    const Eigen::MatrixXd J_g = NumericJacobian(
        [&](const Eigen::VectorXd& d) { return after(Vec3(d), Vec3::Zero()); }, z3, 1e-4);
    const Eigen::MatrixXd J_a = NumericJacobian(
        [&](const Eigen::VectorXd& d) { return after(Vec3::Zero(), Vec3(d)); }, z3, 1e-4);
    const double sg2 = noise.gyroscope_noise_density * noise.gyroscope_noise_density;
    const double sa2 = noise.accelerometer_noise_density * noise.accelerometer_noise_density;
    Mat15 expected = J_g * J_g.transpose() * (sg2 / dt) + J_a * J_a.transpose() * (sa2 / dt);
    expected.block<3, 3>(core::kBg, core::kBg) +=
        Mat3::Identity() * noise.gyroscope_random_walk * noise.gyroscope_random_walk * dt;
    expected.block<3, 3>(core::kBa, core::kBa) +=
        Mat3::Identity() * noise.accelerometer_random_walk * noise.accelerometer_random_walk * dt;
    for (int i = 0; i < 15; i += 3) {
      for (int j = 0; j < 15; j += 3) {
        const Mat3 want = expected.block<3, 3>(i, j), got = tr.Q.block<3, 3>(i, j);
        const double scale = want.cwiseAbs().maxCoeff();
        if (scale == 0.0) {  // the bias blocks off the diagonal, the bias-nav cross blocks
          EXPECT_EQ(got.cwiseAbs().maxCoeff(), 0.0) << "dt " << dt << " block " << i << "," << j;
          continue;
        }
        EXPECT_LE((got - want).cwiseAbs().maxCoeff(), 1e-6 * scale)
            << "dt " << dt << " block " << i << "," << j << "\nQ:\n"
            << got << "\nexpected:\n"
            << want;
      }
    }
  }
}

struct MeasurementCase {
  Vec3 p;
  core::Pose g_sbr, g_sb, g_bc;
};

MeasurementCase RandomCase(core::RandomStream* rng) {
  MeasurementCase c;
  c.g_bc = {
      core::Exp(Vec3(-M_PI / 2, 0, 0) + 0.1 * Vec3(rng->Normal(), rng->Normal(), rng->Normal())),
      0.05 * Vec3(rng->Normal(), rng->Normal(), rng->Normal())};
  c.g_sbr = {core::Exp(Vec3(rng->Normal(), rng->Normal(), rng->Normal())),
             Vec3(rng->Normal(), rng->Normal(), rng->Normal())};
  // The current pose: a small motion from the group pose so the point stays in view.
  c.g_sb = c.g_sbr * core::Pose{core::Exp(0.1 * Vec3(rng->Normal(), rng->Normal(), rng->Normal())),
                                0.3 * Vec3(rng->Normal(), rng->Normal(), rng->Normal())};
  c.p = Vec3(0.2 * rng->Normal(), 0.2 * rng->Normal(), std::log(4.0 + rng->Uniform()));
  return c;
}

TEST(EkfMeasurement, JacobiansMatchNumericDerivatives) {
  core::RandomStream rng(2);
  const core::PinholeCamera cam;
  int checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const MeasurementCase c = RandomCase(&rng);
    core::Vec2 uv;
    FeatureJacobians J;
    if (!PredictFeature(c.p, c.g_sbr, c.g_sb, c.g_bc, cam, &uv, &J)) continue;
    ++checked;
    auto perturb = [](core::Pose g, const Eigen::VectorXd& d) {
      g.R = g.R * core::Exp(Vec3(d.head<3>()));
      g.T += d.tail<3>();
      return g;
    };
    auto predict = [&](const Vec3& p, const core::Pose& r, const core::Pose& b,
                       const core::Pose& e) {
      core::Vec2 out;
      EXPECT_TRUE(PredictFeature(p, r, b, e, cam, &out));
      return Eigen::VectorXd(out);
    };
    const Eigen::VectorXd z6 = Eigen::VectorXd::Zero(6);
    EXPECT_TRUE(MatricesNear(J.d_uv_d_pose,
                             NumericJacobian(
                                 [&](const Eigen::VectorXd& d) {
                                   return predict(c.p, c.g_sbr, perturb(c.g_sb, d), c.g_bc);
                                 },
                                 z6),
                             1e-6));
    EXPECT_TRUE(MatricesNear(J.d_uv_d_group,
                             NumericJacobian(
                                 [&](const Eigen::VectorXd& d) {
                                   return predict(c.p, perturb(c.g_sbr, d), c.g_sb, c.g_bc);
                                 },
                                 z6),
                             1e-6));
    EXPECT_TRUE(MatricesNear(J.d_uv_d_extrinsics,
                             NumericJacobian(
                                 [&](const Eigen::VectorXd& d) {
                                   return predict(c.p, c.g_sbr, c.g_sb, perturb(c.g_bc, d));
                                 },
                                 z6),
                             1e-6));
    EXPECT_TRUE(MatricesNear(J.d_uv_d_feature,
                             NumericJacobian(
                                 [&](const Eigen::VectorXd& d) {
                                   return predict(c.p + Vec3(d), c.g_sbr, c.g_sb, c.g_bc);
                                 },
                                 Eigen::VectorXd::Zero(3)),
                             1e-6));
  }
  EXPECT_GT(checked, 25);
}

TEST(EkfMeasurement, GroupAtTheCurrentPoseSeesTheFeatureAtItsParameters) {
  // Observed from its own group pose, a feature projects to (fx x + cx, fy y + cy).
  const core::PinholeCamera cam;
  const core::Pose g_sb{core::Exp(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3)};
  const core::Pose g_bc{core::Exp(Vec3(-M_PI / 2, 0, 0)), Vec3::Zero()};
  core::Vec2 uv;
  ASSERT_TRUE(PredictFeature(Vec3(0.1, -0.2, std::log(3.0)), g_sb, g_sb, g_bc, cam, &uv));
  EXPECT_LT((uv - core::Vec2(320 + 27.5, 240 - 55)).norm(), 1e-10);
}

TEST(EkfInitializer, LogDepthJacobiansMatchNumeric) {
  const Vec3 X(0.4, -0.7, 3.0), p(0.1, 0.3, 0.7);
  Mat3 d_p_d_X, d_X_d_p;
  LogDepthParameters(X, &d_p_d_X);
  PointOfLogDepth(p, &d_X_d_p);
  EXPECT_TRUE(MatricesNear(
      d_p_d_X,
      NumericJacobian(
          [](const Eigen::VectorXd& v) -> Eigen::VectorXd { return LogDepthParameters(Vec3(v)); },
          X),
      1e-8));
  EXPECT_TRUE(MatricesNear(
      d_X_d_p,
      NumericJacobian(
          [](const Eigen::VectorXd& v) -> Eigen::VectorXd { return PointOfLogDepth(Vec3(v)); }, p),
      1e-8));
  EXPECT_LT((PointOfLogDepth(LogDepthParameters(X)) - X).norm(), 1e-14);
}

TEST(EkfState, CloneRemoveAndCorrectKeepTheCovarianceConsistent) {
  EkfState s;
  s.P = Eigen::MatrixXd::Identity(kCoreDim, kCoreDim);
  s.P(0, 3) = s.P(3, 0) = 0.5;
  AddGroup(&s, 7);
  ASSERT_EQ(s.Dim(), kCoreDim + 6);
  // The clone is perfectly correlated with the pose it copies.
  EXPECT_EQ(s.P.block(kCoreDim, 0, 6, 6), s.P.block(0, 0, 6, 6));
  EXPECT_EQ(s.P.block(kCoreDim, kCoreDim, 6, 6), s.P.block(0, 0, 6, 6));
  Feature f;
  f.track_id = 3;
  f.group_id = 7;
  AddFeature(&s, f, 2.0 * Mat3::Identity());
  ASSERT_EQ(s.Dim(), kCoreDim + 9);
  EXPECT_EQ(s.features[0].index, kCoreDim + 6);
  EXPECT_EQ(s.P(kCoreDim + 6, kCoreDim + 6), 2.0);
  RemoveFeatures(&s, {1});
  EXPECT_EQ(s.Dim(), kCoreDim);  // the emptied group went with its feature
  EXPECT_TRUE(s.groups.empty());
  EXPECT_EQ(s.P(0, 3), 0.5);
}

}  // namespace
}  // namespace viomc::estimators::ekf
