add_library(viomc_simulation
  corruption.cc
  imu.cc
  point_cloud.cc
  pose_spline.cc
  scenario.cc
  scenario_folder.cc
  scenario_io.cc
  tracker.cc
  trajectory.cc
)
target_link_libraries(viomc_simulation PUBLIC viomc_core PRIVATE nlohmann_json::nlohmann_json)
