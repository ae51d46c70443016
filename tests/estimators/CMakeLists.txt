# Tests of estimators/ are added here.
# The contract of estimators/estimator.h, for every name of EstimatorNames().
viomc_add_test(viomc_estimator_contract_test SOURCES estimator_contract_test.cc
               LIBS viomc_experiments)
viomc_add_test(viomc_triangulation_test SOURCES triangulation_test.cc LIBS viomc_estimators)
viomc_add_test(viomc_ekf_test SOURCES ekf_jacobians_test.cc LIBS viomc_estimators)
viomc_add_test(viomc_ekf_trials_test SOURCES ekf_trials_test.cc LIBS viomc_experiments)
viomc_add_test(viomc_ekf_updater_test SOURCES ekf_updater_test.cc LIBS viomc_experiments)
# The shared factor-graph parts (estimators/factors/).
viomc_add_test(viomc_factors_test
               SOURCES factors/pose_manifold_test.cc factors/imu_factor_test.cc
                       factors/reprojection_factor_test.cc factors/prior_factor_test.cc
                       factors/point_reprojection_factor_test.cc factors/schur_complement_test.cc
               LIBS viomc_estimators)
viomc_add_test(viomc_imu_preintegration_test SOURCES factors/imu_preintegration_test.cc
               LIBS viomc_estimators viomc_simulation)
viomc_add_test(viomc_marginalization_test SOURCES factors/marginalization_test.cc
               LIBS viomc_estimators)
# The smoother on whole trials (factory + trial runner) and `viomc run --estimator swf`.
viomc_add_test(viomc_swf_window_test SOURCES swf_window_test.cc LIBS viomc_estimators)
# The smoother's keyframe and gate rules.
viomc_add_test(viomc_swf_frame_rules_test SOURCES swf_frame_rules_test.cc
               LIBS viomc_estimators viomc_evaluation)
viomc_add_test(viomc_swf_marginalization_test SOURCES swf_marginalization_test.cc
               LIBS viomc_estimators)
viomc_add_test(viomc_swf_trial_test SOURCES swf_trial_test.cc LIBS viomc_experiments)
target_compile_definitions(viomc_swf_trial_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_swf_trial_test viomc)
# The noise-free EKF against a truth integrated by RK4, not by the integrator both share.
viomc_add_test(viomc_independent_truth_test SOURCES independent_truth_test.cc
               LIBS viomc_experiments)
# Named variants: a back-end with option overrides.
viomc_add_test(viomc_variant_test SOURCES variant_test.cc LIBS viomc_estimators)
# The full-batch smoother's parts (estimators/batch/).
viomc_add_test(viomc_batch_test SOURCES batch/time_ordered_marginals_test.cc
               LIBS viomc_estimators)
viomc_add_test(viomc_batch_trial_test SOURCES batch/batch_trial_test.cc LIBS viomc_experiments)
# The EKF's joint feature insertion against the linear-Gaussian posterior and a Monte-Carlo.
viomc_add_test(viomc_ekf_insertion_test SOURCES ekf_insertion_test.cc LIBS viomc_estimators)
# The EKF's information along the unobservable directions, with and without FEJ.
viomc_add_test(viomc_ekf_observability_test SOURCES ekf_observability_test.cc
               LIBS viomc_experiments)
