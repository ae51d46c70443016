#include "core/imu_noise.h"

namespace viomc::core {

const OptionTable<ImuNoiseDensities>& ImuNoiseDensities::Table() {
  using O = ImuNoiseDensities;
  static const OptionTable<ImuNoiseDensities> table = {
      {"accelerometer-noise-density", &O::accelerometer_noise_density, NonNegative(),
       "m/s^2/sqrt(Hz)"},
      {"accelerometer-random-walk", &O::accelerometer_random_walk, NonNegative(), "m/s^3/sqrt(Hz)"},
      {"gyroscope-noise-density", &O::gyroscope_noise_density, NonNegative(), "rad/s/sqrt(Hz)"},
      {"gyroscope-random-walk", &O::gyroscope_random_walk, NonNegative(), "rad/s^2/sqrt(Hz)"},
  };
  return table;
}

bool ImuNoiseDensities::IsValid(std::string* why) const {
  return CheckOptions(Table(), *this, why);
}

}  // namespace viomc::core
