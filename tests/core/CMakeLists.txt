viomc_add_test(viomc_core_test
  SOURCES so3_test.cc camera_test.cc random_test.cc imu_integration_test.cc validation_test.cc
          tum_io_test.cc option_table_test.cc
  LIBS viomc_core)
