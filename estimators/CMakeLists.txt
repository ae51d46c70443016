add_library(viomc_estimators
  estimator.cc
  factory.cc
  triangulation.cc
  ekf/ekf.cc
  ekf/ekf_options.cc
  ekf/ekf_measurement.cc
  ekf/ekf_propagator.cc
  ekf/ekf_state.cc
  ekf/ekf_updater.cc
  ekf/feature_initializer.cc
  swf/imu_factor.cc
  swf/imu_preintegration.cc
  swf/marginalization.cc
  swf/pose_manifold.cc
  swf/reprojection_factor.cc
  swf/swf.cc
  swf/swf_options.cc
)
find_package(Ceres REQUIRED)
target_link_libraries(viomc_estimators PUBLIC viomc_core Ceres::ceres)
