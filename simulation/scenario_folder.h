/// A scenario folder read back as a world (`viomc run|sweep --scenario DIR`, docs/world.md
/// "Sweeping a scenario folder"): the files `viomc simulate` writes, or a user's own in the same
/// formats, validated line by line.
#pragma once

#include <string>
#include <vector>

#include "simulation/imu.h"
#include "simulation/scenario.h"

namespace viomc::simulation {

/// The files of a scenario folder, read and checked.
struct ScenarioFolder {
  /// The world the trials run on: trajectory ticks 0..N with the truth (pose, velocity; NaN
  /// after tick 0 without ground truth) and the true IMU of imu.csv (gyro_b, accel_b; tick N
  /// zero), frames every 16th tick 0..N with the tracks of tracks.csv as the perfect
  /// observations (point_id -1: there is no point cloud), camera and extrinsics of camera.yaml.
  World world;
  ImuNoiseOptions imu;             ///< imu.yaml: the noise a trial adds and the estimators are told
  bool has_truth = false;          ///< ground truth at every tick; otherwise only the start state
  std::string truth_file;          ///< groundtruth_exact.csv, groundtruth.csv or start.csv
  std::string checksum;            ///< FNV-1a 64 of the files read (names and bytes), 16 hex digits
  std::vector<std::string> files;  ///< the files read, by name
};

/// Reads the scenario folder `dir`:
///  - imu.csv (required): `timestamp_ns,w_x,w_y,w_z,a_x,a_y,a_z`, sample k at exactly
///    k * 2.5 ms (viomc's fixed 400 Hz), k = 0..N-1; taken as the true, noise-free IMU;
///  - tracks.csv (required): `timestamp_ns,track_id,u,v`, frames at multiples of 40 ms (every
///    16th tick) within [0, N * 2.5 ms], time non-decreasing, ids increasing within a frame;
///    taken as noise-free tracks that the corruptions act on;
///  - camera.yaml (required): Kalibr camchain cam0, pinhole without distortion, T_cam_imu,
///    intrinsics, resolution, timeshift_cam_imu 0;
///  - imu.yaml (required): Kalibr's four densities and update_rate 400;
///  - ground truth (optional): groundtruth_exact.csv (bit-exact) or else groundtruth.csv, a row
///    at every tick 0..N with zero biases; without either, start.csv (one groundtruth.csv row at
///    t = 0) is the state the estimators start from.
/// Lines starting with '#' and a header line are skipped. Throws core::InvalidInput naming
/// file:line (or the folder) on the first problem.
ScenarioFolder ReadScenarioFolder(const std::string& dir);

}  // namespace viomc::simulation
