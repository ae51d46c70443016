# Continuous-time densities, Kalibr's units.
accelerometer_noise_density: 1e-04  # m/s^2/sqrt(Hz)
accelerometer_random_walk: 3e-04  # m/s^3/sqrt(Hz)
gyroscope_noise_density: 1e-05  # rad/s/sqrt(Hz)
gyroscope_random_walk: 5e-06  # rad/s^2/sqrt(Hz)
rostopic: /imu0
update_rate: 400  # Hz
