viomc_add_test(viomc_simulation_test
  SOURCES trajectory_test.cc imu_test.cc tracker_test.cc corruption_test.cc scenario_test.cc
          scenario_io_test.cc scenario_folder_test.cc pose_spline_test.cc
  LIBS viomc_simulation)
