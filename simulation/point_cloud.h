/// The world's landmarks: a point cloud uniform in a box, the same in every trial.
#pragma once

#include <string>
#include <vector>

#include "core/option_table.h"
#include "core/random.h"
#include "core/so3.h"

namespace viomc::simulation {

using core::Vec3;

/// Options of the point cloud; defaults are XIVO's point-cloud world.
struct PointCloudOptions {
  int num_points = 1000;       ///< number of points, [1, 1000000]
  Vec3 box_min{-10, -10, -5};  ///< lower corner of the box, m
  Vec3 box_max{10, 10, 5};     ///< upper corner of the box, m

  /// The command-line options' names, fields, ranges and help (point_cloud.cc).
  static const core::OptionTable<PointCloudOptions>& Table();
  /// True when the count is in range and box_min < box_max; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// Points uniform in the box, drawn x, y, z in turn from the world's "points" stream.
std::vector<Vec3> MakePointCloud(const PointCloudOptions& options, core::RandomStream* rng);

}  // namespace viomc::simulation
