/// The scenario folder of `viomc simulate` (docs/design.md section 7), so that outside tools can
/// replay a trial: ground truth at every IMU tick, the IMU, the tracks, the points, Kalibr-style
/// YAML.
#pragma once

#include <string>
#include <vector>

#include "core/types.h"
#include "simulation/scenario.h"

namespace viomc::simulation {

/// Header of groundtruth.csv.
inline constexpr const char* kGroundTruthHeader =
    "timestamp_ns,p_x,p_y,p_z,q_x,q_y,q_z,q_w,v_x,v_y,v_z,bg_x,bg_y,bg_z,ba_x,ba_y,ba_z";

/// Header of groundtruth_exact.csv: the ground truth with the rotation as its nine matrix entries
/// (row by row), so that it reads back bit for bit (a quaternion costs a few eps per entry).
inline constexpr const char* kExactGroundTruthHeader =
    "timestamp_ns,p_x,p_y,p_z,r_00,r_01,r_02,r_10,r_11,r_12,r_20,r_21,r_22,v_x,v_y,v_z,bg_x,bg_y,"
    "bg_z,ba_x,ba_y,ba_z";

/// Writes groundtruth.tum, groundtruth.csv, groundtruth_exact.csv, imu.csv, tracks.csv,
/// points.csv, camera.yaml and imu.yaml into the existing folder `dir` (each file atomically;
/// every number as the shortest text that reads back exactly). imu.yaml holds `options.imu`,
/// which may differ from the noise `trial` was made with (`viomc simulate --noise-free`).
/// excitation.json is the caller's: it needs evaluation/.
void WriteScenario(const std::string& dir, const World& world, const TrialData& trial,
                   const TrialOptions& options);

/// Reads groundtruth.csv; throws core::InvalidInput naming file:line on a malformed line.
std::vector<core::NavState> ReadGroundTruthCsv(const std::string& path);

}  // namespace viomc::simulation
