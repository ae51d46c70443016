#include "simulation/imu.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/time.h"

namespace viomc::simulation {
namespace {

std::vector<TrajectorySample> Short() {
  TrajectoryOptions options;
  options.duration_s = 20.0;
  core::RandomStream rng(1, "trajectory");
  return SimulateTrajectory(options, &rng);
}

TEST(Imu, ZeroDensitiesGiveTheTrueImuAndZeroBias) {
  const auto t = Short();
  ImuNoiseOptions zero{0, 0, 0, 0};
  core::RandomStream noise(1), bias(2);
  const ImuData imu = SynthesizeImu(t, zero, &noise, &bias);
  ASSERT_EQ(imu.samples.size(), t.size() - 1);
  ASSERT_EQ(imu.b_g.size(), t.size());
  for (size_t k = 0; k < imu.samples.size(); ++k) {
    ASSERT_EQ(imu.samples[k].t_ns, t[k].t_ns);
    ASSERT_EQ(imu.samples[k].gyro, t[k].gyro_b);
    ASSERT_EQ(imu.samples[k].accel, t[k].accel_b);
    ASSERT_EQ(imu.b_a[k], Vec3::Zero());
  }
}

TEST(Imu, WhiteNoiseAndBiasWalkHaveTheDiscretizedStandardDeviations) {
  const auto t = Short();
  const ImuNoiseOptions o;  // the paper's densities
  core::RandomStream noise(3), bias(4);
  const ImuData imu = SynthesizeImu(t, o, &noise, &bias);
  const double dt = core::ToSeconds(core::kImuPeriodNs);
  double sum_na = 0, sum_ng = 0, sum_ba = 0, sum_bg = 0;
  const size_t n = imu.samples.size();
  for (size_t k = 0; k < n; ++k) {
    sum_na += (imu.samples[k].accel - t[k].accel_b - imu.b_a[k]).squaredNorm();
    sum_ng += (imu.samples[k].gyro - t[k].gyro_b - imu.b_g[k]).squaredNorm();
    sum_ba += (imu.b_a[k + 1] - imu.b_a[k]).squaredNorm();
    sum_bg += (imu.b_g[k + 1] - imu.b_g[k]).squaredNorm();
  }
  // Each sum holds 3n squares of N(0, s^2): its mean estimates s^2 with relative standard error
  // sqrt(2 / (3n)) ~ 0.5 %; allow 5 standard errors.
  const double tol = 5.0 * std::sqrt(2.0 / (3.0 * n));
  auto check = [&](double sum, double sigma) {
    EXPECT_NEAR(sum / (3.0 * n) / (sigma * sigma), 1.0, tol);
  };
  check(sum_na, o.accelerometer_noise_density / std::sqrt(dt));
  check(sum_ng, o.gyroscope_noise_density / std::sqrt(dt));
  check(sum_ba, o.accelerometer_random_walk * std::sqrt(dt));
  check(sum_bg, o.gyroscope_random_walk * std::sqrt(dt));
  EXPECT_EQ(imu.b_g[0], Vec3::Zero());
}

TEST(Imu, SampleKCarriesTheBiasesOfTickKAdded) {
  // White noise off, bias walks on: sample k must be the true rate plus b_g[k] and the true
  // specific force plus b_a[k], exactly (one addition each). Rules out the bias subtracted (the
  // opposite sign convention to the estimators' model gyro = w + b_g) and the bias of tick k + 1.
  // With white noise on, the variance test above does not see the sign: over 20 s the flipped
  // bias adds (2 b_g)^2 ~ 1e-9 (rad/s)^2 per axis to a white-noise variance of 4e-8, +2.5 %,
  // under that test's 5-standard-error tolerance of 4.6 %.
  const auto t = Short();
  ImuNoiseOptions o;
  o.accelerometer_noise_density = 0;
  o.gyroscope_noise_density = 0;
  core::RandomStream noise(5), bias(6);
  const ImuData imu = SynthesizeImu(t, o, &noise, &bias);
  double largest_b_g = 0, largest_b_a = 0;
  for (size_t k = 0; k < imu.samples.size(); ++k) {
    ASSERT_EQ(imu.samples[k].gyro, (t[k].gyro_b + imu.b_g[k]).eval()) << k;
    ASSERT_EQ(imu.samples[k].accel, (t[k].accel_b + imu.b_a[k]).eval()) << k;
    largest_b_g = std::max(largest_b_g, imu.b_g[k].norm());
    largest_b_a = std::max(largest_b_a, imu.b_a[k].norm());
  }
  // The walks moved (sigma sqrt(20 s) ~ 2e-5 rad/s, 1.3e-3 m/s^2), so the check has teeth.
  EXPECT_GT(largest_b_g, 1e-6);
  EXPECT_GT(largest_b_a, 1e-4);
}

TEST(Imu, NegativeDensityIsInvalid) {
  ImuNoiseOptions o;
  o.gyroscope_random_walk = -1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("gyroscope-random-walk", 0), 0u);
}

}  // namespace
}  // namespace viomc::simulation
