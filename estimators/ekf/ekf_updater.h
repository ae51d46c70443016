/// The EKF's measurement update (after OpenVINS' updater): one update per frame with every
/// in-state feature, each gated by its own 2-dof Mahalanobis test.
///
/// For feature j with residual r_j = uv_j - pi(...) and Jacobian H_j (2 x n, nonzero only in the
/// 21 columns of the current pose, the extrinsics, its group and itself):
///   gate:   r_j^T (H_j P H_j^T + s^2 I)^-1 r_j <= chi2_2(gate_probability) = -2 ln(1 - p)
///   stack the accepted: S = H P H^T + s^2 I = L L^T,  Y = P H^T L^-T   (n x m)
///   dx = Y L^-1 r,  P <- P - Y Y^T   (the Joseph form at the optimal gain, kept symmetric)
/// P H^T and S are formed from H's blocks (shared pose/extrinsics columns, then each feature's
/// group and own columns), never from a dense H: O(n m) for them, O(n^2 m / 2) for the downdate.
/// Features whose tracks are missing from the frame, or whose point is behind the camera, leave
/// the state (marginalized), and groups left empty with them; so does a feature whose
/// measurement the gate rejected in gate_frames_to_end_track consecutive frames (by default at
/// once), while one rejected fewer times stays and is only left out of this update.
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.h"
#include "estimators/ekf/ekf_options.h"
#include "estimators/ekf/ekf_state.h"
#include "estimators/estimator.h"

namespace viomc::estimators::ekf {

/// What one update did.
struct UpdateOutcome {
  int updated = 0;                       ///< features whose measurement entered the update
  int ended = 0;                         ///< features removed because their track ended
  int rejected = 0;                      ///< measurements gated out
  std::vector<int64_t> rejected_tracks;  ///< of these, the features whose tracks the gate ended
                                         ///< (EkfOptions::gate_frames_to_end_track)
};

/// Updates `state` with frame `f` (the state must be at f's time with P_IX up to date).
UpdateOutcome UpdateWithFrame(const core::FeatureFrame& f, const SensorModel& sensors,
                              const EkfOptions& options, EkfState* state);

}  // namespace viomc::estimators::ekf
