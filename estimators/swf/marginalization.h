/// Marginalization of the window's oldest state with landmarks kept as variables of the prior
/// (`--swf.landmarks-in-prior`; swf.h, "Landmarks in the prior"; docs/swf.md).
///
/// Variables. Every landmark is anchored in a constant copy g_a of its first window frame's pose
/// (FixedAnchorReprojectionFactor), so its value lambda = (alpha, beta, rho) means the same point
/// whatever state leaves: no landmark is ever re-expressed, and one landmark is one variable for
/// its whole track.
///
/// What is marginalized when the oldest state o leaves. The factors F_o that read o: the prior p
/// (if any), the IMU factor o -> o+1, and every sighting made in o (of any landmark). Linearized
/// at the point x_lin (below) they give normal equations over the variables they read,
///   H = sum_f J_f^T W_f J_f,  b = sum_f J_f^T W_f r_f            (normal_equations.h)
/// split into m = (pose_o, motion_o, the landmarks read by F_o that no kept state sees) and
/// k = (the kept states and the landmarks read by F_o that a kept state still sees). The new
/// prior is the Schur complement (schur_complement.h)
///   H* = H_kk - H_km H_mm^+ H_mk,   b* = b_k - H_km H_mm^+ b_m,
/// which is exactly the information that F_o gives the kept variables once m is integrated out
/// (for a linear-Gaussian window it is the marginal of the batch information over everything
/// ever marginalized: tested). Its kept landmarks are thereby variables of the prior, jointly
/// with the states: H* couples them.
///
/// Why nothing is counted twice. Every factor is in exactly one place at any time: F_o leaves
/// the problem (Window::RemoveOldest removes o's sightings, its IMU factor and the old prior) in
/// the same step as its information enters H*, and the factors that stay (sightings in kept
/// states, later IMU factors) never enter F_o. The old prior enters H* once, through F_o, and is
/// replaced. A landmark read by the prior is never removed while the prior reads it (Window's
/// InPrior guards); it leaves only through m, with the prior, when no kept state sees it any
/// more (its track has left view), so its information then goes into H* over the states.
///
/// First-estimate Jacobians (first_estimates). A variable already in the prior p has the
/// linearization point x0_p of p; the factors of F_o are evaluated (residuals and Jacobians)
/// with every such variable at x0_p and every other variable at its current value, and the new
/// prior keeps those points as its own x0. So every Jacobian about a variable that ever enters a
/// prior is taken at one point, its first estimate in the prior: each factor's Jacobians then
/// annihilate the null space N(x_lin) of global position and yaw at that one point (the factors
/// are invariant to them), so H* N = 0 and the prior gains no information along them (tested).
/// Without it (false) each factor is linearized at the current values, which move between
/// marginalizations, and the null spaces of the pieces of H* disagree.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "estimators/factors/prior_factor.h"
#include "estimators/swf/window.h"

namespace viomc::estimators::swf {

/// What marginalizing the oldest state leaves.
struct Marginalized {
  std::unique_ptr<factors::PriorFactor> prior;  ///< nullptr: nothing kept (or not evaluable)
  std::vector<int64_t> eliminated;              ///< tracks whose landmarks leave with the state
};

/// Marginalizes the oldest state of `window` (file comment); the window is not changed (pass
/// `eliminated` to Window::RemoveOldest, then the prior to Window::SetPrior). A factor that
/// cannot be evaluated at the linearization point is left out.
Marginalized MarginalizeOldestKeepingLandmarks(Window* window, bool first_estimates);

}  // namespace viomc::estimators::swf
