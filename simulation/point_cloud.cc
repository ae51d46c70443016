#include "simulation/point_cloud.h"

#include "core/validation.h"

namespace viomc::simulation {

const core::OptionTable<PointCloudOptions>& PointCloudOptions::Table() {
  static const core::OptionTable<PointCloudOptions> table = {
      {"num-points", &PointCloudOptions::num_points, core::InRange(1, 1e6), "points in the cloud"},
  };
  return table;
}

bool PointCloudOptions::IsValid(std::string* why) const {
  if (!core::CheckOptions(Table(), *this, why)) return false;
  for (int i = 0; i < 3; ++i) {
    if (!(box_min[i] < box_max[i])) {
      if (why) *why = "point box must satisfy min < max";
      return false;
    }
  }
  return true;
}

std::vector<Vec3> MakePointCloud(const PointCloudOptions& options, core::RandomStream* rng) {
  std::vector<Vec3> points(options.num_points);
  for (Vec3& p : points) {
    for (int i = 0; i < 3; ++i) p[i] = rng->Uniform(options.box_min[i], options.box_max[i]);
  }
  return points;
}

}  // namespace viomc::simulation
