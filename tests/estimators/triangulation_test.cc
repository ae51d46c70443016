#include "estimators/triangulation.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <limits>
#include <tuple>
#include <vector>

#include "core/errors.h"
#include "core/random.h"
#include "tests/testing/numeric_jacobian.h"

namespace viomc::estimators {
namespace {

using core::Mat3;
using core::Pose;
using core::RandomStream;
using core::Vec2;
using core::Vec3;

constexpr uint64_t kSeed = 20240611;
constexpr double kPi = 3.14159265358979323846;

Vec3 NormalVec3(RandomStream* rs) { return {rs->Normal(), rs->Normal(), rs->Normal()}; }

/// A random two-view case: a point X_0 in front of camera 0 at 2..20 m, camera 1 within ~1.5 m
/// with a rotation up to ~0.4 rad, the point in front of camera 1 and a parallax >= 2 degrees.
struct TwoViewCase {
  Vec3 X_0;
  Pose g_01;
};

TwoViewCase RandomCase(RandomStream* rs) {
  for (;;) {
    TwoViewCase c;
    const Vec3 direction = Vec3(rs->Uniform(-0.6, 0.6), rs->Uniform(-0.5, 0.5), 1.0).normalized();
    c.X_0 = rs->Uniform(2.0, 20.0) * direction;
    c.g_01.T = Vec3(rs->Uniform(-1.5, 1.5), rs->Uniform(-1.5, 1.5), rs->Uniform(-1.0, 1.0));
    c.g_01.R = core::Exp(0.2 * NormalVec3(rs));
    const Vec3 X_1 = c.g_01.Inverse() * c.X_0;
    const Vec3 ray_1_in_0 = c.X_0 - c.g_01.T;
    const double parallax = std::atan2(c.X_0.cross(ray_1_in_0).norm(), c.X_0.dot(ray_1_in_0));
    if (X_1.z() > 0.5 && parallax > 2.0 * kPi / 180.0 && c.g_01.T.norm() > 0.2) return c;
  }
}

/// f rotated by a random small angle (each tangent component N(0, sigma^2)), unit.
Vec3 Perturb(const Vec3& f, double sigma, RandomStream* rs) {
  return core::Exp(sigma * NormalVec3(rs)) * f.normalized();
}

/// sin^2 of the angle between u and v.
double Sin2(const Vec3& u, const Vec3& v) {
  return u.cross(v).squaredNorm() / (u.squaredNorm() * v.squaredNorm());
}

/// The L2 angular cost of a point X_0: sin^2 of the angle between each bearing and the ray from
/// its camera to the point, summed over the two views.
double AngularCost(const Vec3& X_0, const Vec3& f_0, const Vec3& f_1, const Pose& g_01) {
  return Sin2(f_0, X_0) + Sin2(f_1, g_01.Inverse() * X_0);
}

/// The classic midpoint method: the midpoint of the shortest segment between the two rays.
Vec3 Midpoint(const Vec3& f_0, const Vec3& f_1, const Pose& g_01) {
  const Vec3 a = f_0.normalized(), b = g_01.R * f_1.normalized(), T = g_01.T;
  const double c = a.dot(b);
  const double l_0 = (a.dot(T) - c * b.dot(T)) / (1.0 - c * c);
  const double l_1 = l_0 * c - b.dot(T);
  return 0.5 * (l_0 * a + T + l_1 * b);
}

// Noise-free bearings: the rays meet, the correction is zero and the point is exact. Rounding:
// the bearings carry ~1e-16 relative error, amplified by at most depth/baseline / sin(parallax)
// ~ 100 / 0.035 ~ 3e3 here, so ~1e-12; 1e-9 relative leaves margin, while any formula error is
// O(1).
TEST(TriangulateTwoView, ExactBearingsGiveTheExactPoint) {
  RandomStream rs(kSeed, "exact");
  const TriangulationOptions options;
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const TwoViewCase c = RandomCase(&rs);
    const Vec3 X_1 = c.g_01.Inverse() * c.X_0;
    const TwoViewTriangulation result =
        TriangulateTwoView(3.0 * c.X_0, X_1.normalized(), c.g_01, options);
    ASSERT_TRUE(result.ok) << result.reason << " case " << k;
    EXPECT_EQ(result.reason, "");
    const double error = (result.X_0 - c.X_0).norm() / c.X_0.norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-9) << "case " << k;
    EXPECT_LT(result.angular_error_rad, 1e-9);
    EXPECT_NEAR(result.depth_0, c.X_0.z(), 1e-9 * c.X_0.norm());
    EXPECT_NEAR(result.depth_1, X_1.z(), 1e-9 * c.X_0.norm());
    const Vec3 ray_1_in_0 = c.X_0 - c.g_01.T;
    EXPECT_NEAR(result.parallax_rad,
                std::atan2(c.X_0.cross(ray_1_in_0).norm(), c.X_0.dot(ray_1_in_0)), 1e-9);
  }
  std::cout << "exact bearings: worst relative point error " << worst << "\n";
}

// The corrected bearings are coplanar with the baseline: f_0c . (t x R_01 f_1c) = 0. Each is a
// unit vector computed to a few eps, so the triple product is ~1e-15; 1e-13 is far below the
// ~3e-3 violation of the noisy input.
TEST(TriangulateTwoView, CorrectedBearingsSatisfyTheEpipolarConstraint) {
  RandomStream rs(kSeed, "epipolar");
  TriangulationOptions options;
  options.max_angular_error_rad = 0.1;
  for (int k = 0; k < 2000; ++k) {
    const TwoViewCase c = RandomCase(&rs);
    const Vec3 f_0 = Perturb(c.X_0, 3e-3, &rs);
    const Vec3 f_1 = Perturb(c.g_01.Inverse() * c.X_0, 3e-3, &rs);
    const Vec3 t_hat = c.g_01.T.normalized();
    ASSERT_GT(std::abs(f_0.dot(t_hat.cross(c.g_01.R * f_1))), 1e-7);  // the input violates it
    const TwoViewTriangulation result = TriangulateTwoView(f_0, f_1, c.g_01, options);
    ASSERT_TRUE(result.ok) << result.reason;
    EXPECT_NEAR(result.f_0_corrected.norm(), 1.0, 1e-14);
    EXPECT_NEAR(result.f_1_corrected.norm(), 1.0, 1e-14);
    EXPECT_LT(std::abs(result.f_0_corrected.dot(t_hat.cross(c.g_01.R * result.f_1_corrected))),
              1e-13);
    // The reported corrections are the angles between input and corrected bearings, and the
    // point lies on both corrected rays.
    EXPECT_NEAR(result.angular_error_0_rad,
                std::atan2(f_0.cross(result.f_0_corrected).norm(), f_0.dot(result.f_0_corrected)),
                1e-12);
    EXPECT_NEAR(result.angular_error_1_rad,
                std::atan2(f_1.cross(result.f_1_corrected).norm(), f_1.dot(result.f_1_corrected)),
                1e-12);
    EXPECT_LT(Sin2(result.X_0, result.f_0_corrected), 1e-24);
    EXPECT_LT(Sin2(c.g_01.Inverse() * result.X_0, result.f_1_corrected), 1e-24);
  }
}

// Optimality: the L2 method minimizes sum sin^2(correction) over all points in front, so its cost
// is <= the midpoint's and <= that of any nearby point, in every case. Rounding: each sine comes
// from cross products of unit vectors, a few eps absolute, so sin^2 = s^2 carries ~2 s * 1e-15;
// the allowance 1e-14 sqrt(cost) (~3e-17 at a typical cost 1e-5) is far below the gaps tested
// (the midpoint's excess is O(cost); a 1e-4 relative perturbation raises the cost by ~1e-8).
TEST(TriangulateTwoView, OptimalL2CostIsNeverAboveTheMidpointCost) {
  RandomStream rs(kSeed, "optimality");
  TriangulationOptions options;
  options.max_angular_error_rad = 0.1;
  const int n = 2000;
  double cost_opt_sum = 0, cost_mid_sum = 0, error_opt_sum = 0, error_mid_sum = 0;
  double max_error_opt = 0, max_error_mid = 0;
  for (int k = 0; k < n; ++k) {
    const TwoViewCase c = RandomCase(&rs);
    const Vec3 f_0 = Perturb(c.X_0, 3e-3, &rs);
    const Vec3 f_1 = Perturb(c.g_01.Inverse() * c.X_0, 3e-3, &rs);
    const TwoViewTriangulation result = TriangulateTwoView(f_0, f_1, c.g_01, options);
    ASSERT_TRUE(result.ok) << result.reason;
    const Vec3 X_mid = Midpoint(f_0, f_1, c.g_01);
    const double cost_opt = AngularCost(result.X_0, f_0, f_1, c.g_01);
    const double cost_mid = AngularCost(X_mid, f_0, f_1, c.g_01);
    // The cost of the point equals the sum of the squared sines of the reported corrections.
    EXPECT_NEAR(cost_opt,
                std::pow(std::sin(result.angular_error_0_rad), 2) +
                    std::pow(std::sin(result.angular_error_1_rad), 2),
                1e-14 * std::sqrt(cost_opt));
    EXPECT_LE(cost_opt, cost_mid + 1e-14 * std::sqrt(cost_mid)) << "case " << k;
    for (int j = 0; j < 5; ++j) {
      const Vec3 X_near = result.X_0 + 1e-4 * result.X_0.norm() * NormalVec3(&rs);
      const double cost_near = AngularCost(X_near, f_0, f_1, c.g_01);
      EXPECT_LE(cost_opt, cost_near + 1e-14 * std::sqrt(cost_near));
    }
    cost_opt_sum += cost_opt;
    cost_mid_sum += cost_mid;
    const double e_opt = (result.X_0 - c.X_0).norm() / c.X_0.norm();
    const double e_mid = (X_mid - c.X_0).norm() / c.X_0.norm();
    error_opt_sum += e_opt;
    error_mid_sum += e_mid;
    max_error_opt = std::max(max_error_opt, e_opt);
    max_error_mid = std::max(max_error_mid, e_mid);
  }
  EXPECT_LT(cost_opt_sum, cost_mid_sum);
  std::cout << "noisy bearings (3e-3 rad per axis), " << n << " cases:\n"
            << "  mean L2 angular cost: optimal " << cost_opt_sum / n << ", midpoint "
            << cost_mid_sum / n << "\n"
            << "  mean relative 3D error: optimal " << error_opt_sum / n << ", midpoint "
            << error_mid_sum / n << "; max " << max_error_opt << " vs " << max_error_mid << "\n";
}

TEST(TriangulateTwoView, RejectsPointsBehindACamera) {
  const TriangulationOptions options;
  Pose g_01;
  g_01.T = Vec3(1.0, 0.0, 0.0);
  // The two rays' lines meet at X_0 = (0, 0, -5), behind both cameras: the bearings look away.
  const Vec3 X_behind(0.0, 0.0, -5.0);
  const Vec3 X_1_behind = g_01.Inverse() * X_behind;
  TwoViewTriangulation result = TriangulateTwoView(-X_behind, -X_1_behind, g_01, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("cheirality"), std::string::npos) << result.reason;
  EXPECT_NE(result.reason.find("camera 0"), std::string::npos) << result.reason;
  // Diverging rays: camera 0 looks at (0, 0, 5), camera 1 looks away from it.
  const Vec3 X_front(0.0, 0.0, 5.0);
  result = TriangulateTwoView(X_front, -(g_01.Inverse() * X_front), g_01, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("camera 1"), std::string::npos) << result.reason;
  // The same geometry with both bearings at the point is accepted.
  result = TriangulateTwoView(X_front, g_01.Inverse() * X_front, g_01, options);
  EXPECT_TRUE(result.ok) << result.reason;
}

TEST(TriangulateTwoView, RejectsLowParallaxWithTheThresholdAsAnOption) {
  TriangulationOptions options;
  Pose g_01;
  g_01.T = Vec3(1.0, 0.0, 0.0);
  // 1 m baseline, 10 km away: parallax 1e-4 rad, below the 1 degree default.
  const Vec3 X_far(0.0, 0.0, 1e4);
  TwoViewTriangulation result = TriangulateTwoView(X_far, g_01.Inverse() * X_far, g_01, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("parallax"), std::string::npos) << result.reason;
  EXPECT_NEAR(result.parallax_rad, 1e-4, 1e-8);
  // 5 m away: parallax atan(1/5) = 0.197 rad; accepted by default, rejected at 0.25 rad.
  const Vec3 X_near(0.0, 0.0, 5.0);
  result = TriangulateTwoView(X_near, g_01.Inverse() * X_near, g_01, options);
  EXPECT_TRUE(result.ok) << result.reason;
  options.min_parallax_rad = 0.25;
  result = TriangulateTwoView(X_near, g_01.Inverse() * X_near, g_01, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("parallax"), std::string::npos) << result.reason;
  // No baseline at all.
  result = TriangulateTwoView(X_near, X_near, Pose(), TriangulationOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("baseline"), std::string::npos) << result.reason;
}

TEST(TriangulateTwoView, RejectsLargeAngularErrorsAndDepthsOutOfRange) {
  TriangulationOptions options;
  Pose g_01;
  g_01.T = Vec3(1.0, 0.0, 0.0);
  // Bearing 1 tilted 0.1 rad out of the epipolar plane y = 0: the L2 correction splits it,
  // ~0.05 rad each, above the 0.01 rad default.
  const Vec3 X(0.0, 0.0, 5.0);
  const Vec3 f_1 = core::Exp(Vec3(0.1, 0.0, 0.0)) * (g_01.Inverse() * X);
  TwoViewTriangulation result = TriangulateTwoView(X, f_1, g_01, options);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("angular error"), std::string::npos) << result.reason;
  EXPECT_GT(result.angular_error_rad, 0.04);
  options.max_angular_error_rad = 0.1;
  EXPECT_TRUE(TriangulateTwoView(X, f_1, g_01, options).ok);

  // 2 km with a 100 m baseline: parallax 0.05 rad passes, depth 2000 m > 1000 m does not.
  g_01.T = Vec3(100.0, 0.0, 0.0);
  const Vec3 X_far(0.0, 0.0, 2000.0);
  result = TriangulateTwoView(X_far, g_01.Inverse() * X_far, g_01, TriangulationOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("depth"), std::string::npos) << result.reason;
  // 5 cm in front of camera 0 with a 1 cm baseline: below min_depth 0.1 m.
  g_01.T = Vec3(0.01, 0.0, 0.0);
  const Vec3 X_close(0.0, 0.0, 0.05);
  result = TriangulateTwoView(X_close, g_01.Inverse() * X_close, g_01, TriangulationOptions());
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("depth"), std::string::npos) << result.reason;
}

TEST(TriangulationOptions, IsValidNamesTheBadField) {
  std::string why;
  EXPECT_TRUE(TriangulationOptions().IsValid(&why));
  TriangulationOptions options;
  options.min_depth = -1.0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("min_depth"), std::string::npos) << why;
  options = TriangulationOptions();
  options.max_angular_error_rad = 0.0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("max_angular_error_rad"), std::string::npos) << why;
  options = TriangulationOptions();
  options.min_parallax_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("min_parallax_rad"), std::string::npos) << why;
  options = TriangulationOptions();
  options.max_depth = 0.05;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_THROW(TriangulateTwoView(Vec3(0, 0, 1), Vec3(0, 0, 1), Pose(), options),
               core::InvalidInput);
}

TEST(EstimatorTriangulationOptions, AngularGateIsFivePixelSigmasOverTheFocalLength) {
  // One pixel at the principal point subtends 1 / fx rad, so a 5-sigma correction is
  // 5 sigma / fx: 1e-2 rad for sigma 1 px, fx 500 px, 2.5e-2 for sigma 2.5 px. Rules out
  // multiplying by fx (5 sigma fx = 2500 rad, clamped to pi/2: the gate accepts everything; the
  // other triangulation tests pass with it) and a gate that ignores sigma. The clamp's ends: sigma
  // 0 gives 1e-4, sigma 1e6 gives pi/2. The other fields pass through (parallax in rad).
  const TriangulationOptions o = EstimatorTriangulationOptions(2.0, 0.2, 80.0, 1.0, 500.0);
  EXPECT_NEAR(o.max_angular_error_rad, 1e-2, 1e-15);
  EXPECT_NEAR(EstimatorTriangulationOptions(2.0, 0.2, 80.0, 2.5, 500.0).max_angular_error_rad,
              2.5e-2, 1e-15);
  EXPECT_EQ(EstimatorTriangulationOptions(2.0, 0.2, 80.0, 0.0, 500.0).max_angular_error_rad, 1e-4);
  EXPECT_EQ(EstimatorTriangulationOptions(2.0, 0.2, 80.0, 1e6, 500.0).max_angular_error_rad,
            M_PI / 2);
  EXPECT_NEAR(o.min_parallax_rad, 2.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(o.min_depth, 0.2);
  EXPECT_EQ(o.max_depth, 80.0);
}

/// Camera pose in s at centre C looking at X_s (z axis toward it), turned by a small rotation.
Pose LookAt(const Vec3& C, const Vec3& X_s, const Vec3& jitter) {
  const Vec3 z = (X_s - C).normalized();
  const Vec3 x = z.cross(Vec3(0.0, 0.0, 1.0)).normalized();
  Pose g_sc;
  g_sc.R.col(0) = x;
  g_sc.R.col(1) = z.cross(x);
  g_sc.R.col(2) = z;
  g_sc.R = g_sc.R * core::Exp(jitter);
  g_sc.T = C;
  return g_sc;
}

// Jacobians against central differences. For pixel functions |f| ~ 1e3 px, so rounding in the
// difference is ~eps * 1e3 / h ~ 2e-7 px and truncation h^2 |f'''| / 6 ~ 1e-9; relative to the
// Jacobian scale (>= 100 px per unit) that is < 1e-8, so tol 1e-7; a wrong term is O(1).
TEST(InverseDepth, JacobiansMatchNumericDerivatives) {
  RandomStream rs(kSeed, "jacobians");
  const core::PinholeCamera camera;
  for (int k = 0; k < 50; ++k) {
    const Vec3 p(rs.Uniform(-0.8, 0.8), rs.Uniform(-0.6, 0.6), rs.Uniform(0.05, 1.0));
    Pose g_ia;
    g_ia.R = core::Exp(0.2 * NormalVec3(&rs));
    g_ia.T = 0.5 * NormalVec3(&rs);
    if ((g_ia.R * Vec3(p.x(), p.y(), 1.0) + p.z() * g_ia.T).z() < 0.3) continue;
    Eigen::Matrix<double, 2, 3> J;
    ProjectInverseDepth(p, g_ia, camera, &J);
    auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return ProjectInverseDepth(Vec3(x), g_ia, camera);
    };
    EXPECT_TRUE(testing::MatricesNear(J, testing::NumericJacobian(f, p), 1e-7));
    // The pixel is the projection of the point itself.
    const Vec3 X_i = g_ia * Vec3(p.x() / p.z(), p.y() / p.z(), 1.0 / p.z());
    EXPECT_LT((ProjectInverseDepth(p, g_ia, camera) - camera.Project(X_i)).norm(), 1e-9);

    Pose g_sa;
    g_sa.R = core::Exp(NormalVec3(&rs));
    g_sa.T = 3.0 * NormalVec3(&rs);
    Mat3 d_X;
    const Vec3 X_s = InverseDepthToPoint(p, g_sa, &d_X);
    auto h = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return InverseDepthToPoint(Vec3(x), g_sa);
    };
    // |X_s| <= ~30 m and rho >= 0.05: rounding ~eps * 30 / h ~ 1e-8 against |J| up to 400.
    EXPECT_TRUE(testing::MatricesNear(d_X, testing::NumericJacobian(h, p), 1e-7));
    EXPECT_LT((PointToInverseDepth(g_sa.Inverse() * X_s) - p).norm(), 1e-12);
  }
}

/// Six cameras on an arc ~6 m from X_s, a 3 m spread, each turned a little.
std::vector<Observation> ArcObservations(const Vec3& X_s, const core::PinholeCamera& camera,
                                         RandomStream* rs) {
  std::vector<Observation> obs;
  for (int i = 0; i < 6; ++i) {
    const Vec3 C(-1.5 + 0.6 * i, -6.0 + 0.1 * i * i, 0.3 * std::sin(i));
    Observation o;
    o.g_sc = LookAt(C, X_s, 0.1 * NormalVec3(rs));
    o.uv = camera.Project(o.g_sc.Inverse() * X_s);
    obs.push_back(o);
  }
  return obs;
}

TEST(RefineInverseDepth, ConvergesFromAPerturbedStart) {
  RandomStream rs(kSeed, "refine");
  const core::PinholeCamera camera;
  const Vec3 X_s(1.0, 2.0, 0.5);
  const std::vector<Observation> obs = ArcObservations(X_s, camera, &rs);
  // 30% too far along the anchor ray, plus 0.3 m sideways.
  const Vec3 C_a = obs[2].g_sc.T;
  const Vec3 start = C_a + 1.3 * (X_s - C_a) + Vec3(0.3, 0.0, -0.2);
  const RefinedPoint refined = RefineInverseDepth(obs, 2, start, camera, 1.0);
  EXPECT_TRUE(refined.converged) << refined.reason;
  EXPECT_EQ(refined.reason, "");
  EXPECT_LE(refined.iterations, 10);
  // Exact pixels: the minimum is the true point, to rounding (~1e-15 relative, amplified by the
  // conditioning of the geometry, ~1e2).
  EXPECT_LT((refined.X_s - X_s).norm(), 1e-9 * X_s.norm());
  EXPECT_LT(refined.rms_px, 1e-9);
  EXPECT_NEAR(refined.inverse_depth.z(), 1.0 / (obs[2].g_sc.Inverse() * X_s).z(), 1e-10);
  std::cout << "refinement from a 30% depth error: " << refined.iterations << " iterations\n";

  // One step is not enough from there: reported, not hidden.
  const RefinedPoint one_step = RefineInverseDepth(obs, 2, start, camera, 1.0, 1);
  EXPECT_FALSE(one_step.converged);
  EXPECT_NE(one_step.reason.find("iteration limit"), std::string::npos) << one_step.reason;

  // A start behind the anchor camera.
  const RefinedPoint behind = RefineInverseDepth(obs, 2, C_a - (X_s - C_a), camera, 1.0);
  EXPECT_FALSE(behind.converged);
  EXPECT_NE(behind.reason.find("front"), std::string::npos) << behind.reason;

  EXPECT_THROW(RefineInverseDepth(obs, 6, X_s, camera, 1.0), core::InvalidInput);
  EXPECT_THROW(RefineInverseDepth(obs, 0, X_s, camera, 0.0), core::InvalidInput);
  EXPECT_THROW(RefineInverseDepth({obs[0]}, 0, X_s, camera, 1.0), core::InvalidInput);
}

/// Sample covariance of whitened errors w_k = L^-1 e_k (P = L L^T) and their mean.
void WhitenedMoments(const std::vector<Vec3>& errors, const Mat3& P, Mat3* S, Vec3* mean) {
  const Mat3 L_inv = Eigen::LLT<Mat3>(P).matrixL().solve(Mat3::Identity());
  const double n = errors.size();
  *mean = Vec3::Zero();
  for (const Vec3& e : errors) *mean += L_inv * e / n;
  *S = Mat3::Zero();
  for (const Vec3& e : errors) {
    const Vec3 w = L_inv * e - *mean;
    *S += w * w.transpose() / (n - 1.0);
  }
}

// The Gauss-Newton covariance against a Monte-Carlo spread. With errors whitened by the predicted
// covariance, w ~ N(0, I) to first order; over n = 2000 draws a sample variance has standard
// error sqrt(2/(n-1)) = 0.032, a sample cross-covariance and a mean 1/sqrt(n) = 0.022; the
// tolerances are 5 of those. The geometry (6 views over 3 m at 6 m, 0.5 px) keeps the relative
// depth std near 1%, so the neglected second-order effects are ~1%, well inside. A covariance off
// by a factor 1.4 (sigma vs sigma^2 at 0.5 px: factor 2) fails.
TEST(RefineInverseDepth, CovarianceMatchesMonteCarloSpread) {
  RandomStream rs(kSeed, "covariance");
  const core::PinholeCamera camera;
  const Vec3 X_s(1.0, 2.0, 0.5);
  const std::vector<Observation> obs = ArcObservations(X_s, camera, &rs);
  const double sigma_px = 0.5;
  const size_t anchor = 0;
  const RefinedPoint truth = RefineInverseDepth(obs, anchor, X_s, camera, sigma_px);
  ASSERT_TRUE(truth.converged) << truth.reason;

  const int n = 2000;
  std::vector<Vec3> errors_X, errors_p;
  for (int k = 0; k < n; ++k) {
    std::vector<Observation> noisy = obs;
    for (Observation& o : noisy) o.uv += sigma_px * Vec2(rs.Normal(), rs.Normal());
    const RefinedPoint r = RefineInverseDepth(noisy, anchor, X_s, camera, sigma_px);
    ASSERT_TRUE(r.converged) << r.reason << " draw " << k;
    errors_X.push_back(r.X_s - truth.X_s);
    errors_p.push_back(r.inverse_depth - truth.inverse_depth);
  }
  const double var_tol = 5.0 * std::sqrt(2.0 / (n - 1));
  const double cross_tol = 5.0 / std::sqrt(n);
  for (const auto& [errors, P, name] :
       {std::make_tuple(errors_X, truth.covariance_X_s, "X_s"),
        std::make_tuple(errors_p, truth.covariance_inverse_depth, "inverse depth")}) {
    Mat3 S;
    Vec3 mean;
    WhitenedMoments(errors, P, &S, &mean);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(S(i, i), 1.0, var_tol) << name << " axis " << i;
      EXPECT_NEAR(mean(i), 0.0, cross_tol) << name << " axis " << i;
      for (int j = 0; j < i; ++j) EXPECT_NEAR(S(i, j), 0.0, cross_tol) << name;
    }
    std::cout << name << ": whitened sample variances " << S.diagonal().transpose()
              << " (tolerance +-" << var_tol << "), mean " << mean.transpose() << "\n";
  }
  std::cout << "predicted std of X_s (m): "
            << truth.covariance_X_s.diagonal().cwiseSqrt().transpose() << "\n";
}

TEST(TriangulateTrack, UsesTheWidestPairAndRecoversThePoint) {
  RandomStream rs(kSeed, "track");
  const core::PinholeCamera camera;
  const Vec3 X_s(0.5, 0.0, 0.0);
  // Centres along x at 6 m; the widest pair is x = -1.0 (index 3) and x = 2.0 (index 1).
  std::vector<Observation> obs;
  for (const double x : {0.1, 2.0, 0.4, -1.0, 0.8}) {
    Observation o;
    o.g_sc = LookAt(Vec3(x, -6.0, 0.0), X_s, 0.05 * NormalVec3(&rs));
    o.uv = camera.Project(o.g_sc.Inverse() * X_s);
    obs.push_back(o);
  }
  const TrackTriangulation result = TriangulateTrack(obs, camera, TriangulationOptions());
  ASSERT_TRUE(result.ok) << result.reason;
  EXPECT_EQ(result.index_0, 1u);
  EXPECT_EQ(result.index_1, 3u);
  EXPECT_LT((result.X_s - X_s).norm(), 1e-9 * X_s.norm() + 1e-12);

  // The refined point from there stays put and reports a sensible covariance.
  const RefinedPoint refined = RefineInverseDepth(obs, 0, result.X_s, camera, 1.0);
  EXPECT_TRUE(refined.converged) << refined.reason;
  EXPECT_LT((refined.X_s - X_s).norm(), 1e-9);

  const TrackTriangulation single = TriangulateTrack({obs[0]}, camera, TriangulationOptions());
  EXPECT_FALSE(single.ok);
  EXPECT_NE(single.reason.find("2 observations"), std::string::npos) << single.reason;
}

}  // namespace
}  // namespace viomc::estimators
