/// The IMU noise model that the simulator draws from and every estimator assumes.
#pragma once

#include <string>

#include "core/option_table.h"

namespace viomc::core {

/// Continuous-time IMU noise densities (Kalibr's names); defaults are the paper's (a RealSense
/// d435i-like device).
struct ImuNoiseDensities {
  double accelerometer_noise_density = 1e-4;  ///< white noise, m/s^2/sqrt(Hz), >= 0
  double gyroscope_noise_density = 1e-5;      ///< white noise, rad/s/sqrt(Hz), >= 0
  double accelerometer_random_walk = 3e-4;    ///< bias random walk, m/s^3/sqrt(Hz), >= 0
  double gyroscope_random_walk = 5e-6;        ///< bias random walk, rad/s^2/sqrt(Hz), >= 0

  /// The command-line options' names, fields, ranges and help (imu_noise.cc).
  static const OptionTable<ImuNoiseDensities>& Table();
  /// True when every density is finite and >= 0; otherwise says why.
  bool IsValid(std::string* why) const;
};

}  // namespace viomc::core
