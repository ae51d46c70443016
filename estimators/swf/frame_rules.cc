#include "estimators/swf/frame_rules.h"

#include <cmath>

namespace viomc::estimators::swf {

KeyframeParallax MeanCompensatedParallax(
    const core::Pose& g_sc_p, const core::Pose& g_sc_n,
    const std::unordered_map<int64_t, core::Vec2>& sightings_p,
    const std::unordered_map<int64_t, core::Vec2>& sightings_n, const core::PinholeCamera& camera) {
  const core::Mat3 R_np = g_sc_n.R.transpose() * g_sc_p.R;
  KeyframeParallax out;
  double sum = 0.0;
  for (const auto& [track, uv_n] : sightings_n) {
    const auto it = sightings_p.find(track);
    if (it == sightings_p.end()) continue;
    const core::Vec3 f_n = R_np * camera.Unproject(it->second);
    if (!(f_n.z() > 0)) continue;
    sum += (uv_n - camera.Project(f_n)).norm();
    ++out.shared;
  }
  if (out.shared > 0) out.mean_px = sum / out.shared;
  return out;
}

double SightingGate(double probability) {
  return probability < 1.0 ? -2.0 * std::log1p(-probability) : INFINITY;
}

}  // namespace viomc::estimators::swf
