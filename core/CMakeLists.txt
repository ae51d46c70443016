add_library(viomc_core
  allocator.cc
  camera.cc
  folders.cc
  imu_integration.cc
  imu_noise.cc
  option_table.cc
  random.cc
  so3.cc
  text_io.cc
  tum_io.cc
  validation.cc
)
target_include_directories(viomc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(viomc_core PUBLIC Eigen3::Eigen)
