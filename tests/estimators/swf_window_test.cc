/// The smoother's window books (estimators/swf/window.h): re-anchoring a landmark is an exact
/// change of variables.
#include <gtest/gtest.h>

#include "core/so3.h"
#include "estimators/swf/window.h"
#include "estimators/triangulation.h"

namespace viomc::estimators::swf {
namespace {

using core::Vec3;

TEST(SwfWindow, ReanchorKeepsEverySightingsResidual) {
  // Three states 0.5 m apart looking at one point 4 m ahead, its sightings perturbed by up to a
  // pixel; the landmark anchored in state 0, then moved to state 1 with the same point
  // re-expressed (swf.h, "Re-anchoring"). Each residual of the states 1 and 2 is then the same
  // function of the same point: equal to floating-point accuracy (~1e-12 px for residuals of
  // ~1 px and coordinates of ~4 m).
  SensorModel sensors;
  Window window(sensors, nullptr, 4);
  std::vector<core::NavState> x(3);
  for (int i = 0; i < 3; ++i) {
    x[i].t_ns = i * 100'000'000;
    x[i].R_sb = core::Exp(Vec3(0.02 * i, -0.01 * i, 0.03 * i));
    x[i].T_sb = Vec3(0.5 * i, 0.1 * i, 0.0);
  }
  const Vec3 X_s = (x[0].R_sb * sensors.g_bc.R) * Vec3(0.2, -0.1, 4.0) + x[0].T_sb;
  window.Reset(x[0]);
  const int64_t track = 7;
  for (int i = 0; i < 3; ++i) {
    if (i > 0) {
      factors::ImuPreintegration p(Vec3::Zero(), Vec3::Zero(), sensors.imu);
      p.Integrate({Vec3::Zero(), Vec3(0, 0, 9.81), 0.1});
      window.AddState(x[i].t_ns, x[i], std::make_unique<factors::ImuFactor>(p, sensors.gravity_s));
    }
    const core::Pose g_sc = core::Pose{x[i].R_sb, x[i].T_sb} * sensors.g_bc;
    core::FeatureFrame f;
    f.t_ns = x[i].t_ns;
    f.features.push_back(
        {track, sensors.camera.Project(g_sc.Inverse() * X_s) + core::Vec2(0.7 * i, -0.4)});
    window.AddSightings(f);
  }
  const core::Pose g_sc0 = factors::GetPose(window.states()[0]->pose) * sensors.g_bc;
  const core::Pose g_sc1 = factors::GetPose(window.states()[1]->pose) * sensors.g_bc;
  auto l = std::make_unique<Landmark>();
  l->track_id = track;
  l->anchor_id = window.states()[0]->id;
  double values[3];
  l->inverse_depth = values;
  Eigen::Map<Vec3> values_out(values);
  values_out = PointToInverseDepth(g_sc0.Inverse() * X_s);
  ASSERT_TRUE(window.AddLandmark(std::move(l)));
  Landmark* landmark = window.landmarks().at(track).get();
  ASSERT_EQ(landmark->sightings.size(), 3u);
  double before[3];
  bool ok = false;
  for (int i = 0; i < 3; ++i) {
    before[i] = window.SquaredResidual(landmark->sightings[i], &ok);
    ASSERT_TRUE(ok);
    EXPECT_GT(before[i], 0.01);  // the perturbation shows
  }
  window.RemoveSightingIn(landmark, window.states()[0]->id);
  window.Reanchor(track, window.states()[1]->id, PointToInverseDepth(g_sc1.Inverse() * X_s));
  ASSERT_EQ(landmark->sightings.size(), 2u);
  EXPECT_EQ(landmark->anchor_id, window.states()[1]->id);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(landmark->sightings[i].state_id, window.states()[i + 1]->id);
    EXPECT_NEAR(window.SquaredResidual(landmark->sightings[i], &ok), before[i + 1], 1e-10);
    EXPECT_TRUE(ok);
  }
  // The anchor's own sighting is now the landmark-only residual.
  EXPECT_EQ(landmark->sightings[0].blocks.size(), 1u);
  EXPECT_EQ(landmark->sightings[1].blocks.size(), 3u);
}

}  // namespace
}  // namespace viomc::estimators::swf
