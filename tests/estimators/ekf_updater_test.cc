/// The EKF update (UpdateWithFrame), which forms P H^T and S from H's blocks and downdates P by
/// a symmetric rank-m product, against the textbook update with a dense H and the Joseph form.
/// And its gate: when a rejected measurement ends its feature's track (gate_frames_to_end_track).
#include "estimators/ekf/ekf_updater.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>

#include "estimators/ekf/ekf.h"
#include "estimators/ekf/ekf_measurement.h"
#include "experiments/trial_runner.h"
#include "simulation/scenario.h"
#include "tests/testing/displaced_track.h"

namespace viomc::estimators::ekf {
namespace {

struct Fixture {
  SensorModel sensors;
  EkfOptions options;
  EkfState state;  ///< right after the update with `frame`
  core::FeatureFrame frame;
};

/// The EKF on the default world at 1 px until it holds `features` features (or 40 s have
/// passed); the frame it was just updated with measures all of them again.
Fixture MakeFixture(int features) {
  static const simulation::World world = simulation::MakeWorld(simulation::WorldOptions{});
  simulation::TrialOptions trial_options;
  trial_options.corruption.sigma_px = 1.0;
  const simulation::TrialData trial = simulation::MakeTrial(world, trial_options, {3, 0, 0});
  Fixture fx;
  fx.sensors = experiments::SensorsFor(world.options, trial_options, 1.0);
  fx.options.max_features = features;
  Ekf ekf(fx.sensors, fx.options);
  ekf.Initialize(simulation::GroundTruth(world, trial.imu)[0], experiments::RunOptions{}.Prior());
  size_t frame = 0;
  for (size_t k = 0; k < trial.imu.samples.size() / 2; ++k) {
    ekf.AddImu(trial.imu.samples[k]);
    while (frame < trial.frames.size() && trial.frames[frame].t_ns <= trial.imu.samples[k].t_ns) {
      ekf.AddFrame(trial.frames[frame]);
      fx.state = ekf.state();
      fx.frame = trial.frames[frame];
      ++frame;
      if (static_cast<int>(fx.state.features.size()) == features) return fx;
    }
  }
  return fx;
}

/// Max |a_ij| of a matrix.
double MaxAbs(const Eigen::MatrixXd& a) { return a.cwiseAbs().maxCoeff(); }

class UpdateVsTextbook : public ::testing::TestWithParam<int> {};

TEST_P(UpdateVsTextbook, SameCovarianceAndCorrection) {
  const Fixture fx = MakeFixture(GetParam());
  const EkfState& before = fx.state;
  const int n = before.Dim();
  const int count = static_cast<int>(before.features.size());
  ASSERT_GE(count, GetParam() / 2) << "the fixture should hold features";

  // Textbook: dense H (m x n), S = H P H^T + R, K = P H^T S^-1, Joseph form, dx = K r.
  const int m = 2 * count;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd r(m);
  const core::Pose g_sb{before.imu.R_sb, before.imu.T_sb};
  for (int j = 0; j < count; ++j) {
    const Feature& feature = before.features[j];
    const Group* group = before.FindGroup(feature.group_id);
    core::Vec2 predicted;
    FeatureJacobians J;
    ASSERT_TRUE(PredictFeature(feature.p, group->g_sb, g_sb, before.g_bc, fx.sensors.camera,
                               &predicted, &J));
    H.block<2, 6>(2 * j, core::kRot) = J.d_uv_d_pose;
    H.block<2, 6>(2 * j, kExtrinsicsOffset) = J.d_uv_d_extrinsics;
    H.block<2, 6>(2 * j, group->index) = J.d_uv_d_group;
    H.block<2, 3>(2 * j, feature.index) = J.d_uv_d_feature;
    core::Vec2 uv = core::Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
    for (const auto& o : fx.frame.features) {
      if (o.track_id == feature.track_id) uv = o.uv;
    }
    r.segment<2>(2 * j) = uv - predicted;
  }
  ASSERT_TRUE(r.allFinite()) << "every in-state feature is measured in its own frame";
  const double sigma2 = fx.sensors.assumed_sigma_px * fx.sensors.assumed_sigma_px;
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(m, m) * sigma2;
  const Eigen::MatrixXd S = H * before.P * H.transpose() + R;
  const Eigen::MatrixXd K = S.ldlt().solve(H * before.P).transpose();
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(n, n) - K * H;
  const Eigen::MatrixXd P_ref = I_KH * before.P * I_KH.transpose() + K * R * K.transpose();
  const Eigen::VectorXd dx_ref = K * r;

  EkfState fast = before;
  const UpdateOutcome outcome = UpdateWithFrame(fx.frame, fx.sensors, fx.options, &fast);
  ASSERT_EQ(outcome.updated, count);
  ASSERT_EQ(fast.Dim(), n);

  // Both evaluate the same expressions in double in another order; the differences are rounding,
  // bounded by ~ m eps kappa(S) times the size of what the update changes (K H P), with a safety
  // factor 100. A wrong block of H or a wrong downdate changes P by O(|K H P|) instead.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(S);
  const double kappa = svd.singularValues()(0) / svd.singularValues()(m - 1);
  const double change = MaxAbs(K * H * before.P);
  const double eps = std::numeric_limits<double>::epsilon();
  const double tol_P = 100.0 * m * eps * kappa * change;
  std::printf("n %d  m %d  kappa(S) %.3g  |KHP| %.3g  tol %.3g  |dP| %.3g\n", n, m, kappa, change,
              tol_P, MaxAbs(fast.P - P_ref));
  ASSERT_LT(tol_P, 1e-6 * change) << "the tolerance must be able to see a wrong update";
  EXPECT_LE(MaxAbs(fast.P - P_ref), tol_P);
  EXPECT_EQ(MaxAbs(fast.P - fast.P.transpose()), 0.0) << "P stays exactly symmetric";

  // The correction: apply dx_ref to a copy and compare the nominal states.
  EkfState ref = before;
  ApplyCorrection(&ref, dx_ref);
  const double tol_x = 100.0 * m * eps * kappa * dx_ref.cwiseAbs().maxCoeff();
  EXPECT_LE((fast.imu.T_sb - ref.imu.T_sb).cwiseAbs().maxCoeff(), tol_x);
  EXPECT_LE((fast.imu.V_sb - ref.imu.V_sb).cwiseAbs().maxCoeff(), tol_x);
  EXPECT_LE(core::Log(ref.imu.R_sb.transpose() * fast.imu.R_sb).norm(), tol_x);
  for (int j = 0; j < count; ++j) {
    EXPECT_LE((fast.features[j].p - ref.features[j].p).cwiseAbs().maxCoeff(), tol_x)
        << "feature " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(Features, UpdateVsTextbook, ::testing::Values(30, 60, 120));

TEST(EkfUpdater, TheGateEndsATrackAfterItsFramesToEndInARow) {
  // A measurement 40 px off (40 sigma; the 2-dof 0.997 gate is at 3.4 sigma of the innovation,
  // whose std is about the pixel's once the feature is converged) is rejected. With
  // gate_frames_to_end_track 1 (today) one such frame removes the feature and ends its track;
  // with 2 one frame does not (the clean frames after it reset the count), two in a row do; with
  // 0 nothing ends it.
  const auto in_state = [](const Ekf& ekf, int64_t track) {
    const auto& f = ekf.state().features;
    return std::any_of(f.begin(), f.end(), [&](const Feature& x) { return x.track_id == track; });
  };
  testing::ExpectTheGateEndsATrackAfterItsFramesToEndInARow<Ekf>(EkfOptions{}, in_state);
}

}  // namespace
}  // namespace viomc::estimators::ekf
