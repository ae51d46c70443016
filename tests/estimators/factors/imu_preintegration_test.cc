/// IMU preintegration: exact agreement with the integrator on noise-free samples,
/// bias Jacobians against re-integration, and the covariance against seeded Monte-Carlo runs
/// (white noise alone, and the simulator's IMU with its bias walk).
#include "estimators/factors/imu_preintegration.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "core/imu_integration.h"
#include "core/random.h"
#include "core/so3.h"
#include "core/time.h"
#include "estimators/factors/imu_factor.h"
#include "simulation/imu.h"
#include "tests/testing/numeric_jacobian.h"
#include "tests/testing/random_values.h"

namespace viomc::estimators::factors {
namespace {

using core::Mat3;
using core::Vec3;
using testing::MatricesNear;
using testing::NumericJacobian;
using testing::RandomVec3;

/// A smoothly varying IMU sequence of `ticks` 2.5 ms samples.
std::vector<ImuStep> RandomSteps(core::RandomStream* rng, int ticks) {
  std::vector<ImuStep> steps;
  Vec3 w = RandomVec3(rng, 1.0), a = Vec3(0, 0, 9.81) + RandomVec3(rng, 1.0);
  for (int k = 0; k < ticks; ++k) {
    w += RandomVec3(rng, 0.05);
    a += RandomVec3(rng, 0.2);
    steps.push_back({w, a, 0.0025});
  }
  return steps;
}

/// Entries of the sample covariance S of `runs` Gaussian draws more than 5 standard errors from
/// Sigma's, with var(S_ij) = (Sigma_ii Sigma_jj + Sigma_ij^2) / runs; *worst gets the largest z.
int EntriesOutside(const Eigen::MatrixXd& S, const Eigen::MatrixXd& Sigma, int runs,
                   double* worst) {
  int outside = 0;
  for (Eigen::Index i = 0; i < S.rows(); ++i) {
    for (Eigen::Index j = 0; j < S.cols(); ++j) {
      const double se = std::sqrt((Sigma(i, i) * Sigma(j, j) + Sigma(i, j) * Sigma(i, j)) / runs);
      const double z = std::abs(S(i, j) - Sigma(i, j)) / se;
      *worst = std::max(*worst, z);
      outside += z > 5.0;
    }
  }
  return outside;
}

TEST(ImuPreintegration, StepsBetweenHoldsEachSampleUntilTheNext) {
  std::vector<core::ImuSample> samples(4);
  for (int k = 0; k < 4; ++k) {
    samples[k].t_ns = k * 2'500'000;
    samples[k].gyro = Vec3::Constant(k);
  }
  const std::vector<ImuStep> steps = StepsBetween(samples, 1'000'000, 9'000'000);
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_DOUBLE_EQ(steps[0].dt, 0.0015);
  EXPECT_DOUBLE_EQ(steps[0].gyro.x(), 0.0);
  EXPECT_DOUBLE_EQ(steps[3].dt, 0.0015);  // the last sample holds until t1
  EXPECT_DOUBLE_EQ(steps[3].gyro.x(), 3.0);
}

TEST(ImuPreintegration, MatchesDirectIntegrationOfNoiseFreeSamples) {
  core::RandomStream rng(11);
  const Vec3 gravity_s(0, 0, -9.81);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<ImuStep> steps = RandomSteps(&rng, 16 * (1 + trial));
    core::NavState x_i;
    x_i.R_sb = core::Exp(RandomVec3(&rng, 1.0));
    x_i.T_sb = RandomVec3(&rng, 3.0);
    x_i.V_sb = RandomVec3(&rng, 1.0);
    x_i.b_g = RandomVec3(&rng, 0.01);
    x_i.b_a = RandomVec3(&rng, 0.1);
    core::Kinematics direct{x_i.R_sb, x_i.T_sb, x_i.V_sb};
    for (const ImuStep& s : steps) {
      direct = core::IntegrateImuStep(direct, s.gyro - x_i.b_g, s.accel - x_i.b_a, s.dt, gravity_s);
    }
    ImuPreintegration p(x_i.b_g, x_i.b_a, core::ImuNoiseDensities{});
    p.Integrate(steps);
    const core::NavState x_j = p.Predict(x_i, gravity_s);
    // Floating-point accuracy: the two differ only in the order of the same operations.
    EXPECT_LT(core::RotationAngle(direct.R_sb.transpose() * x_j.R_sb), 1e-13) << trial;
    EXPECT_LT((direct.T_sb - x_j.T_sb).norm(), 1e-12 * (1 + direct.T_sb.norm())) << trial;
    EXPECT_LT((direct.V_sb - x_j.V_sb).norm(), 1e-12 * (1 + direct.V_sb.norm())) << trial;
  }
}

TEST(ImuPreintegration, BiasJacobiansMatchReintegration) {
  core::RandomStream rng(12);
  const std::vector<ImuStep> steps = RandomSteps(&rng, 64);
  const Vec3 b_g0 = RandomVec3(&rng, 0.01), b_a0 = RandomVec3(&rng, 0.1);
  ImuPreintegration p0(b_g0, b_a0, core::ImuNoiseDensities{});
  p0.Integrate(steps);
  auto deltas = [&](const Eigen::VectorXd& db) -> Eigen::VectorXd {
    ImuPreintegration p = p0;
    p.Reintegrate(b_g0 + db.head<3>(), b_a0 + db.tail<3>());
    Eigen::VectorXd e(9);
    e << core::Log(p0.dR().transpose() * p.dR()), p.dP() - p0.dP(), p.dV() - p0.dV();
    return e;
  };
  EXPECT_TRUE(
      MatricesNear(p0.bias_jacobian(), NumericJacobian(deltas, Eigen::VectorXd::Zero(6)), 1e-7));
  // The first-order correction is accurate to second order: halving the bias change divides
  // the error against re-integration by about 4 (in [3, 5]).
  auto correction_error = [&](double scale) {
    const Vec3 db_g = scale * Vec3(1e-3, -2e-3, 1e-3), db_a = scale * Vec3(1e-2, 2e-2, -1e-2);
    Mat3 dR;
    Vec3 dV, dP;
    p0.Corrected(b_g0 + db_g, b_a0 + db_a, &dR, &dV, &dP);
    ImuPreintegration p1 = p0;
    p1.Reintegrate(b_g0 + db_g, b_a0 + db_a);
    Eigen::Matrix<double, 9, 1> e;
    e << core::Log(dR.transpose() * p1.dR()), dP - p1.dP(), dV - p1.dV();
    return e.norm();
  };
  const double ratio = correction_error(1.0) / correction_error(0.5);
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
  EXPECT_LT(correction_error(1.0), 1e-6);
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  // N noisy copies of one noise-free sequence, each sample corrupted as the simulator does
  // (white noise N(0, density^2 / dt) per axis, held over the tick). The errors
  // e = (Log(dR^T dR_n), dP_n - dP, dV_n - dV) are zero-mean to first order, so the sample
  // covariance S = (1/N) sum e e^T estimates Sigma entry by entry with, for Gaussian e,
  //   var(S_ij) = (Sigma_ii Sigma_jj + Sigma_ij^2) / N.
  // Each entry must lie within 5 of its standard errors (a false alarm of about 6e-7 per entry,
  // 5e-5 for all 81; entries are correlated, so near-misses come in groups), and the mean of e^T
  // Sigma^-1 e (chi-square, 9 dof, variance 18 / N) within 5 of its standard errors of 9.
  // Linearization error is negligible at these noise levels (relative ~ 1e-4), far below the
  // standard errors (~ 2 %).
  core::RandomStream rng(13);
  const std::vector<ImuStep> steps = RandomSteps(&rng, 40);
  core::ImuNoiseDensities noise;
  noise.gyroscope_noise_density = 1e-3;
  noise.accelerometer_noise_density = 1e-2;
  const Vec3 b_g = RandomVec3(&rng, 0.01), b_a = RandomVec3(&rng, 0.1);
  ImuPreintegration nominal(b_g, b_a, noise);
  nominal.Integrate(steps);
  const Mat9& Sigma = nominal.covariance();
  const Mat9 Sigma_inv = Sigma.inverse();

  constexpr int kRuns = 20000;
  core::RandomStream noise_rng(core::DeriveSeed(0, "swf_preintegration_mc2"));
  Mat9 S = Mat9::Zero();
  double chi2_sum = 0.0;
  for (int n = 0; n < kRuns; ++n) {
    ImuPreintegration p(b_g, b_a, noise);
    for (const ImuStep& s : steps) {
      ImuStep noisy = s;
      noisy.gyro += RandomVec3(&noise_rng, noise.gyroscope_noise_density / std::sqrt(s.dt));
      noisy.accel += RandomVec3(&noise_rng, noise.accelerometer_noise_density / std::sqrt(s.dt));
      p.Integrate(noisy);
    }
    Eigen::Matrix<double, 9, 1> e;
    e << core::Log(nominal.dR().transpose() * p.dR()), p.dP() - nominal.dP(), p.dV() - nominal.dV();
    S += e * e.transpose();
    chi2_sum += e.dot(Sigma_inv * e);
  }
  S /= kRuns;
  double worst = 0.0;
  const int outside = EntriesOutside(S, Sigma, kRuns, &worst);
  EXPECT_EQ(outside, 0) << "worst entry " << worst << " standard errors off";
  const double chi2_mean = chi2_sum / kRuns;
  EXPECT_NEAR(chi2_mean, 9.0, 5.0 * std::sqrt(18.0 / kRuns));
  std::printf(
      "Monte-Carlo preintegration covariance: worst entry %.2f standard errors, "
      "mean e^T Sigma^-1 e = %.3f (9 +- %.3f)\n",
      worst, chi2_mean, std::sqrt(18.0 / kRuns));
}

/// Mean of r^T C^-1 r over the runs, for a 15x15 residual covariance C.
double MeanChiSquare(const std::vector<Eigen::Matrix<double, 15, 1>>& r, const Mat15& C) {
  const Mat15 C_inv = C.inverse();
  double sum = 0.0;
  for (const auto& e : r) sum += e.dot(C_inv * e);
  return sum / r.size();
}

TEST(ImuPreintegration, CovarianceWithBiasWalkMatchesTheSimulatorsImu) {
  // The simulator's own IMU (simulation::SynthesizeImu: white noise and a bias walk from b_0 = 0,
  // one increment per tick) over one 0.25 s interval, integrated about the true start bias 0.
  // The residual of imu_factor.h at the truth, r = (Log(dR^T dR_true), dP_true - dP,
  // dV_true - dV, b_g_N - b_g_0, b_a_N - b_a_0), must have the covariance Sigma15 (eq.
  // preint_cov_walk). The walk densities are chosen so that it matters: it adds about as much
  // velocity and rotation variance as the white noise, and correlates velocity with the
  // accelerometer bias residual by ~0.6. Same criteria as the test above, for 15 dimensions:
  // each entry of the sample covariance within 5 standard errors, and the mean of r^T C^-1 r
  // within 5 of its standard errors (sqrt(30 / N)) of 15, which the covariance without the walk
  // inside the interval (blockdiag(Sigma, walk over Dt)) must miss. The linearization error
  // (bias changes ~0.035 m/s^2, 3.5e-3 rad/s over the interval) is ~1e-3 relative, below the
  // standard errors (~3 %).
  core::RandomStream rng(14);
  const std::vector<ImuStep> truth = RandomSteps(&rng, 100);
  std::vector<simulation::TrajectorySample> trajectory(truth.size() + 1);
  for (size_t k = 0; k < trajectory.size(); ++k) {
    trajectory[k].t_ns = static_cast<int64_t>(k) * core::kImuPeriodNs;
    if (k < truth.size()) {
      trajectory[k].gyro_b = truth[k].gyro;
      trajectory[k].accel_b = truth[k].accel;
    }
  }
  core::ImuNoiseDensities noise;
  noise.gyroscope_noise_density = 1e-3;
  noise.accelerometer_noise_density = 1e-2;
  noise.gyroscope_random_walk = 7e-3;
  noise.accelerometer_random_walk = 7e-2;
  ImuPreintegration nominal(Vec3::Zero(), Vec3::Zero(), noise, true);
  nominal.Integrate(truth);
  const Mat15& Sigma = nominal.covariance_with_bias_walk();
  // Without the flag the same preintegration gives today's covariance; with it, the 9x9 part of
  // the white noise alone is unchanged.
  ImuPreintegration plain(Vec3::Zero(), Vec3::Zero(), noise);
  plain.Integrate(truth);
  EXPECT_TRUE(MatricesNear(plain.covariance(), nominal.covariance(), 0.0));

  constexpr int kRuns = 8000;
  core::RandomStream noise_rng(core::DeriveSeed(0, "swf_preintegration_walk_noise"));
  core::RandomStream bias_rng(core::DeriveSeed(0, "swf_preintegration_walk_bias"));
  std::vector<Eigen::Matrix<double, 15, 1>> r(kRuns);
  Mat15 S = Mat15::Zero();
  for (int n = 0; n < kRuns; ++n) {
    const simulation::ImuData imu =
        simulation::SynthesizeImu(trajectory, noise, &noise_rng, &bias_rng);
    ImuPreintegration p(Vec3::Zero(), Vec3::Zero(), core::ImuNoiseDensities{});
    p.Integrate(StepsBetween(imu.samples, 0, trajectory.back().t_ns));
    r[n] << core::Log(p.dR().transpose() * nominal.dR()), nominal.dP() - p.dP(),
        nominal.dV() - p.dV(), imu.b_g.back(), imu.b_a.back();
    S += r[n] * r[n].transpose();
  }
  S /= kRuns;
  double worst = 0.0;
  const int outside = EntriesOutside(S, Sigma, kRuns, &worst);
  EXPECT_EQ(outside, 0) << "worst entry " << worst << " standard errors off";
  const double se_chi2 = std::sqrt(30.0 / kRuns);
  const double chi2_walk = MeanChiSquare(r, ImuResidualCovariance(nominal));
  const double chi2_plain = MeanChiSquare(r, ImuResidualCovariance(plain));
  EXPECT_NEAR(chi2_walk, 15.0, 5.0 * se_chi2);
  EXPECT_GT(chi2_plain, 15.0 + 5.0 * se_chi2);
  std::printf(
      "Monte-Carlo preintegration with bias walk: worst entry %.2f standard errors, "
      "mean r^T C^-1 r = %.3f with the walk inside, %.3f without (15 +- %.3f)\n",
      worst, chi2_walk, chi2_plain, se_chi2);
}

}  // namespace
}  // namespace viomc::estimators::factors
