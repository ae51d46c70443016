# End-to-end tests of the viomc program; VIOMC_BINARY names the built executable.
viomc_add_test(viomc_cli_test SOURCES cli_test.cc LIBS viomc_core nlohmann_json::nlohmann_json)
target_compile_definitions(viomc_cli_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_cli_test viomc)
# `viomc eval` end to end (bad input: one line, exit 2).
viomc_add_test(viomc_eval_command_test SOURCES eval_command_test.cc
               LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(viomc_eval_command_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_eval_command_test viomc)
# Sweeps: presets, exact sums, checkpoints, manifests, the runner (threads, shards, resume) in-process.
viomc_add_test(viomc_sweep_presets_test SOURCES sweep_presets_test.cc LIBS viomc_experiments)
viomc_add_test(viomc_trial_metrics_test SOURCES trial_metrics_test.cc
               LIBS viomc_experiments nlohmann_json::nlohmann_json)
viomc_add_test(viomc_exact_sums_test SOURCES exact_sums_test.cc LIBS viomc_experiments)
viomc_add_test(viomc_checkpoint_test SOURCES checkpoint_test.cc LIBS viomc_experiments)
viomc_add_test(viomc_manifest_test SOURCES manifest_test.cc LIBS viomc_experiments)
viomc_add_test(viomc_sweep_test SOURCES sweep_test.cc LIBS viomc_experiments)
# `viomc sweep` / `viomc merge` end to end: bad input, SIGKILL and Ctrl-C then --resume, shards.
viomc_add_test(viomc_sweep_command_test SOURCES sweep_command_test.cc)
target_compile_definitions(viomc_sweep_command_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_sweep_command_test viomc)
# The reliability promises under bad input and faults (issue 19), end to end, one test per class.
viomc_add_test(viomc_hardening_test SOURCES hardening_test.cc)
target_compile_definitions(viomc_hardening_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_hardening_test viomc)
# Seeded mutation fuzzing of the file readers (TUM, CSV, checkpoint, manifest, INI variant
# lines) on the corpus in fuzz_corpus/, a fixed budget; also run under the sanitizer build.
viomc_add_test(viomc_reader_fuzz_test SOURCES reader_fuzz_test.cc LIBS viomc_experiments)
target_compile_definitions(viomc_reader_fuzz_test
                           PRIVATE VIOMC_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus")
# Estimator regression through a fixed-seed sweep compared with golden/ within Monte-Carlo spread.
viomc_add_test(viomc_sweep_golden_test SOURCES sweep_golden_test.cc
               LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(viomc_sweep_golden_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_sweep_golden_test viomc)
# `viomc report` end to end: bad input, valid PNG/SVG figures, the page in headless Chromium,
# sweeps with one estimator, a missing setting or an interrupted run.
viomc_add_test(viomc_report_command_test SOURCES report_command_test.cc
               LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(viomc_report_command_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_report_command_test viomc)
# report.py and its package viomc_report as Python unit tests: the box plots' vertical scale,
# the metric list and experiments read from report_data.json, the script end to end.
add_test(NAME ReportScript.Helpers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/report_test.py
                 ${PROJECT_SOURCE_DIR}/experiments/report/report.py)
viomc_add_test(viomc_cramer_rao_test SOURCES cramer_rao_test.cc LIBS viomc_experiments)
# The trial runner's start state drawn from the prior.
viomc_add_test(viomc_trial_runner_test SOURCES trial_runner_test.cc LIBS viomc_experiments)
# `viomc run|sweep --scenario` end to end: byte-identical to the world that wrote the folder
# (a tiny sweep: 3 settings x 2 trials of 2 s), shards, resume, no ground truth, bad input.
viomc_add_test(viomc_scenario_command_test SOURCES scenario_command_test.cc
               LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(viomc_scenario_command_test PRIVATE VIOMC_BINARY="$<TARGET_FILE:viomc>")
add_dependencies(viomc_scenario_command_test viomc)
