/// TUM trajectory files: `t tx ty tz qx qy qz qw` per line, t in seconds (readable by evo).
#pragma once

#include <string>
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
/// count, a field that is not a finite number, a position coordinate beyond 1e9 m, a zero
/// quaternion, or a time stamp smaller than the previous one (equal stamps are accepted). `name` is used in the messages only.
std::vector<StampedPose> ParseTum(const std::string& text, const std::string& name);

/// Reads a TUM file: ReadFile (InvalidInput "PATH: cannot read") then ParseTum.
std::vector<StampedPose> ReadTum(const std::string& path);

}  // namespace viomc::core
