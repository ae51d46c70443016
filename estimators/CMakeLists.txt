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
  ekf/feature_insertion.cc
  factors/imu_factor.cc
  factors/imu_preintegration.cc
  factors/normal_equations.cc
  factors/pose_manifold.cc
  factors/prior_factor.cc
  factors/reprojection_factor.cc
  factors/schur_complement.cc
  swf/swf.cc
  swf/swf_options.cc
  swf/window.cc
)
find_package(Ceres REQUIRED)
target_link_libraries(viomc_estimators PUBLIC viomc_core Ceres::ceres)
