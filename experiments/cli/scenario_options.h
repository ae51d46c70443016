/// Command-line options of the world and of a trial, shared by simulate, run and sweep.
#pragma once

#include <cstdint>
#include <string>

#include "experiments/cli/command_line.h"
#include "simulation/scenario.h"
#include "simulation/scenario_folder.h"

namespace viomc::experiments {

/// Adds --world-seed and the options of the world's parts (WorldOptions::ForEachTable). The seed
/// is kept as text in *world_seed_text and parsed by FinishWorldOptions.
void AddWorldOptions(po::options_description* desc, simulation::WorldOptions* world,
                     std::string* world_seed_text);

/// Adds the corruption options (--sigma-px, ...) and the IMU noise densities (Kalibr names).
void AddTrialOptions(po::options_description* desc, simulation::TrialOptions* trial);

/// Parses the seed and validates the world; throws core::InvalidInput naming the option.
void FinishWorldOptions(const std::string& world_seed_text, simulation::WorldOptions* world);

/// Validates the trial options; throws core::InvalidInput naming the option.
void FinishTrialOptions(const simulation::TrialOptions& trial);

/// Adds --scenario DIR (run and sweep).
void AddScenarioOption(po::options_description* desc, std::string* scenario_dir);

/// Reads the --scenario folder (simulation::ReadScenarioFolder) for run and sweep. The options of
/// the simulated world (--world-seed, --duration, the trajectory, point and tracker options) are
/// refused with it, naming the option; the IMU densities not given on the command line are taken
/// from imu.yaml (*trial), the world's options from the folder (*world). Throws
/// core::InvalidInput.
simulation::ScenarioFolder LoadScenario(const std::string& dir, const po::variables_map& vm,
                                        simulation::WorldOptions* world,
                                        simulation::TrialOptions* trial);

/// The line run and sweep print for a scenario without ground truth ("" when it has one).
std::string NoTruthNote(const simulation::ScenarioFolder& scenario, const std::string& dir);

/// Parses a non-negative 64-bit integer seed, or throws InvalidInput("--OPTION: ...").
uint64_t ParseSeed(const std::string& text, const std::string& option);

}  // namespace viomc::experiments
