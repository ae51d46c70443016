# Tests of estimators/ are added here.
# The contract of estimators/estimator.h, for every name of EstimatorNames().
viomc_add_test(viomc_estimator_contract_test SOURCES estimator_contract_test.cc
               LIBS viomc_experiments)
viomc_add_test(viomc_triangulation_test SOURCES triangulation_test.cc LIBS viomc_estimators)
viomc_add_test(viomc_ekf_test SOURCES ekf_jacobians_test.cc LIBS viomc_estimators)
viomc_add_test(viomc_ekf_trials_test SOURCES ekf_trials_test.cc LIBS viomc_experiments)
viomc_add_test(viomc_ekf_updater_test SOURCES ekf_updater_test.cc LIBS viomc_experiments)
viomc_add_test(viomc_swf_factors_test SOURCES swf_factors_test.cc LIBS viomc_estimators)
viomc_add_test(viomc_swf_preintegration_test SOURCES swf_preintegration_test.cc
               LIBS viomc_estimators)
viomc_add_test(viomc_swf_marginalization_test SOURCES swf_marginalization_test.cc
               LIBS viomc_estimators)
# The smoother on whole trials (factory + trial runner) and `viomc run --estimator swf`.
viomc_add_test(viomc_swf_trial_test SOURCES swf_trial_test.cc LIBS viomc_experiments)
target_compile_definitions(viomc_swf_trial_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_swf_trial_test viomc)
