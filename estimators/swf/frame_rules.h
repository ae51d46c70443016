/// The smoother's two per-frame rules (swf.h), as free functions so they can be tested alone:
/// which frame becomes a keyframe, and which sighting passes the gate.
#pragma once

#include <cstdint>
#include <unordered_map>

#include "core/camera.h"
#include "core/so3.h"

namespace viomc::estimators::swf {

/// The mean rotation-compensated parallax of the tracks two frames share.
struct KeyframeParallax {
  double mean_px = 0.0;  ///< mean over the shared tracks, px (0 when none is shared)
  int shared = 0;        ///< tracks seen in both frames, in front of the newer camera
};

/// Parallax of frame n against frame p with the rotation between them taken out: each bearing
/// f_p of p is rotated into n's camera, f_n = R_np f_p with R_np = R_sn^T R_sp, and the parallax of
/// a track is |uv_n - pi(f_n)|. A camera that only rotates has zero parallax; one that moves by
/// T_pn (in s) sees a point X_s with parallax |pi(R_sn^T (X_s - T_sn)) - pi(R_sn^T (X_s - T_sp))|.
/// Tracks whose rotated bearing is behind n's camera are not counted.
KeyframeParallax MeanCompensatedParallax(
    const core::Pose& g_sc_p, const core::Pose& g_sc_n,
    const std::unordered_map<int64_t, core::Vec2>& sightings_p,
    const std::unordered_map<int64_t, core::Vec2>& sightings_n, const core::PinholeCamera& camera);

/// The gate on a sighting's squared whitened pixel residual r^2 (2 dof): the chi-square(2)
/// quantile of `probability`, Q = -2 log(1 - p) (the CDF of chi-square(2) is 1 - exp(-x/2));
/// infinite (no gate) for p >= 1. 11.62 for p = 0.997.
double SightingGate(double probability);

}  // namespace viomc::estimators::swf
