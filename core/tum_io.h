/// Pose files as evo reads them: TUM (`t tx ty tz qx qy qz qw` per line, t in seconds) and the
/// EuRoC ground-truth CSV (state_groundtruth_estimate0/data.csv: `timestamp_ns, px, py, pz, qw,
/// qx, qy, qz, ...`, further columns ignored).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/so3.h"

namespace viomc::core {

/// A pose with its time stamp.
struct StampedPose {
  double t_s = 0.0;  ///< time, s
  Pose g;            ///< e.g. g_sb
};

/// TUM text of the poses (Hamilton quaternion with w >= 0, shortest round-trip numbers).
std::string FormatTum(const std::vector<StampedPose>& poses);

/// Parses TUM text: one pose per line as 8 numbers separated by any white space; empty lines and
/// lines whose first non-blank character is '#' are skipped, and so is a leading UTF-8 BOM. The
/// quaternion is normalized (as evo does). Throws InvalidInput("NAME:LINE: why") for a wrong column
/// count, a field that is not a finite number, a position coordinate beyond 1e9 m, a quaternion
/// whose norm is zero or overflows, or a time stamp smaller than the previous one (equal stamps
/// are accepted). `name` is used in the messages only.
std::vector<StampedPose> ParseTum(const std::string& text, const std::string& name);

/// Reads a TUM file: ReadFile (InvalidInput "PATH: cannot read") then ParseTum.
std::vector<StampedPose> ReadTum(const std::string& path);

/// Parses EuRoC ground-truth CSV text: comma-separated, at least 8 fields per line (timestamp in
/// integer nanoseconds, position, quaternion w x y z; more fields are ignored), t_s = ns / 1e9 as
/// evo computes it. Empty lines, '#' lines, a BOM and a first line that is a header (its first
/// field not a number) are skipped. The quaternion is normalized. Throws InvalidInput("NAME:LINE:
/// why") for the same faults as ParseTum (the pose checks are one function of both), and for
/// viomc's own groundtruth.csv (quaternion x y z w, header "timestamp_ns,p_x,...") says to give
/// groundtruth.tum instead.
std::vector<StampedPose> ParseEurocGroundTruth(const std::string& text, const std::string& name);

/// Format of a pose file.
enum class PoseFileFormat {
  kAuto,   ///< EuRoC when the first data line contains a comma, TUM otherwise
  kTum,    ///< ParseTum
  kEuroc,  ///< ParseEurocGroundTruth
};

/// Parses "auto", "tum" or "euroc"; false (format untouched) otherwise.
bool ParsePoseFileFormat(std::string_view name, PoseFileFormat* format);

/// The format kAuto resolves to for this text (kTum or kEuroc).
PoseFileFormat DetectPoseFileFormat(const std::string& text);

/// Reads a TUM or EuRoC ground-truth file (kAuto: DetectPoseFileFormat).
std::vector<StampedPose> ReadPoses(const std::string& path, PoseFileFormat format);

}  // namespace viomc::core
