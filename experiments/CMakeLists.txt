# The experiment library: trial runner (and later sweeps, result store, report).
add_library(viomc_experiments
  trial_metrics.cc
  trial_runner.cc
  sweep_presets.cc
  sweep_folder.cc
  sweep.cc
  merge.cc
  exact_sums.cc
  checkpoint.cc
  manifest.cc
  result_files.cc
  cramer_rao.cc
)
target_link_libraries(viomc_experiments PUBLIC viomc_simulation viomc_estimators viomc_evaluation
                      Threads::Threads PRIVATE nlohmann_json::nlohmann_json)

# The `viomc` program: one file per sub-command under cli/.
add_executable(viomc
  cli/command_line.cc
  cli/commands.cc
  cli/main.cc
  cli/simulate_command.cc
  cli/excitation_command.cc
  cli/eval_command.cc
  cli/scenario_options.cc
  cli/estimator_cli.cc
  cli/run_command.cc
  cli/sweep_command.cc
  cli/merge_command.cc
  cli/report_command.cc
  cli/bound_command.cc
)
target_link_libraries(viomc PRIVATE viomc_experiments viomc_simulation viomc_evaluation Boost::program_options
                      nlohmann_json::nlohmann_json)
target_compile_definitions(viomc PRIVATE VIOMC_VERSION="${PROJECT_VERSION}"
                           VIOMC_GIT_COMMIT="${VIOMC_GIT_COMMIT}"
                           # `viomc report` runs this script (or report/report.py next to the binary).
                           VIOMC_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report/report.py")

# Installed layout: bin/viomc with bin/report/report.py next to it, where `viomc report` looks
# first (a build tree uses the source path compiled in as VIOMC_REPORT_SCRIPT), and the script's
# package bin/report/viomc_report/ beside it, which Python finds from the script's own folder.
install(TARGETS viomc RUNTIME DESTINATION bin)
install(FILES report/report.py DESTINATION bin/report)
install(DIRECTORY report/viomc_report DESTINATION bin/report FILES_MATCHING PATTERN "*.py")
