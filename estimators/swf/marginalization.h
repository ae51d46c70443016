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
///
/// Landmarks at their current values (first_estimates with first_estimate_landmarks false).
/// Only the states of p are set to their x0_p; every landmark, in p or not, is linearized at its
/// current value, and the new prior's x0 for it is that value. p itself is linear in its
/// variables, r_p(x) = r0_p + J_p (x [-] x0_p), so evaluating it at another point of a landmark
/// changes r_p but not J_p: p still enters H* exactly, as its own quadratic. What changes is the
/// point at which the new sightings' Jacobians about the landmark are taken: a landmark enters
/// the prior with its first sighting's marginalization, often right after its triangulation
/// from a few frames, when its depth can be off by tens of percent; with FEJ every later
/// sighting's information about it is taken at that depth for its whole track. The price: the
/// landmark coordinates move with a global translation and yaw (the anchor poses are constants),
/// so the pieces of H* no longer share one null space along those directions (second order in
/// the landmark's move, as without FEJ).
///
/// Transporting the prior's null space (transport_null_space, with first_estimate_landmarks
/// false). Let N(x) be the tangent of the global motion (translation t, yaw a about gravity) at
/// x, four columns (GaugeNullSpace): every factor is invariant under it, so its Jacobian at one
/// point x annihilates N(x). The old prior p, r_p = r0_p + J_p (x [-] x0_p), is evaluated with
/// its landmarks at their current values, so its variables are at x_lin != x0_p, and J_p
/// annihilates (but for the start prior's own information along them) N(x0_p), not N(x_lin):
/// the two differ in the landmark rows, as a landmark in the fixed-anchor parametrization
/// moves with the global motion. The new pieces at x_lin annihilate N(x_lin); the sum of both
/// annihilates neither, and the new prior gains information along the null space (measured:
/// yaw NEES ~6 for one dimension on 80 s trials). Transported, p enters as
///   J'_p = J_p + J_p (N(x0_p) - N(x_lin)) N(x_lin)^+,   r'_p = r_p(x_lin),   x0' = x_lin
/// with N^+ = (N^T N)^-1 N^T, so J'_p N(x_lin) = J_p N(x0_p): along the null space at the new
/// point p holds exactly what it held along it at its own point (the start prior's draw
/// information, nothing more), and J'_p - J_p is of the order of the landmarks' move. The new
/// prior then gains nothing along N(x_lin) (tested), while every landmark is still linearized
/// at its current value. This plays the role that the observability constraint of OC-EKF plays
/// for a filter; it is not exact for the nonlinear problem, whose p is only a linearization.
///
/// A non-keyframe (marginalize_non_keyframes; MarginalizeStateKeepingLandmarks with a state n
/// that has a predecessor p and a successor m in the window). F_n is the prior p (whatever it
/// reads: it passes through the Schur complement unchanged where it does not touch n), the IMU
/// factors p -> n and n -> m, and every sighting made in n. m = (pose_n, motion_n, the landmarks
/// read by F_n that no other state sees), k = the rest of what F_n reads: then p, m, the
/// landmarks n saw that other states also see, and the prior's variables. The new prior is the
/// same Schur complement H*, b*. It is exact in the same sense as for the oldest state: the
/// IMU factors p -> n -> m, marginalized at one point, are the information about (x_p, x_m)
/// that the one merged factor p -> m would carry to first order, and n's sightings, which
/// Window::DropNewest would drop, are in H* as well. The window then holds no IMU factor between
/// p and m (the prior links them), and the prior reads the newest state m, which it constrains
/// from then on (so m, too, is marginalized, not dropped, if it is no keyframe).
#pragma once

#include <Eigen/Core>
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
Marginalized MarginalizeOldestKeepingLandmarks(Window* window, bool first_estimates,
                                               bool first_estimate_landmarks = true,
                                               bool transport_null_space = false);

/// Marginalizes state `index` of `window` (file comment: the oldest for index 0, a non-keyframe
/// for 0 < index < states - 1); the window is not changed (pass `eliminated` to
/// Window::RemoveState, then the prior to Window::SetPrior). For index 0 the same as
/// MarginalizeOldestKeepingLandmarks.
Marginalized MarginalizeStateKeepingLandmarks(Window* window, size_t index, bool first_estimates,
                                              bool first_estimate_landmarks = true,
                                              bool transport_null_space = false);

/// N(x) (file comment): the tangent of the global motion x -> (Rz(a) R, Rz(a) T + t, Rz(a) V,
/// b_g, b_a; points X_s -> Rz(a) X_s + t) at the values x of `variables` (ambient vectors, in
/// order), one row per tangent dimension and one column per generator (t_x, t_y, t_z, a), by
/// central differences (error O(eps^2) ~ 1e-10 relative). A variable of size 3 must be a
/// landmark of `window` (it is moved through its constant anchor pose).
Eigen::MatrixXd GaugeNullSpace(const Window& window,
                               const std::vector<factors::Variable>& variables,
                               const std::vector<std::vector<double>>& x);

}  // namespace viomc::estimators::swf
