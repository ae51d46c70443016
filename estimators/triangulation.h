/// Feature triangulation shared by the estimators (docs/design.md section 5): the two-view method
/// that minimizes angular error, after S. H. Lee and J. Civera, "Closed-form optimal two-view
/// triangulation based on angular errors", ICCV 2019, and a multi-view Gauss-Newton refinement
/// of an anchored inverse-depth point on pixel reprojection error.
///
/// Two-view method (the paper's L2 variant)
/// ----------------------------------------
/// Frames 0 and 1 are two camera frames; g_01 = (R_01, T_01) maps frame-1 coordinates into
/// frame 0: X_0 = R_01 X_1 + T_01, so T_01 is the centre of camera 1 seen from camera 0. Given
/// unit bearings f_0 (in frame 0) and f_1 (in frame 1), write both rays in frame 0:
///   ray 0: X = l_0 a,          a = f_0
///   ray 1: X = T_01 + l_1 b,   b = R_01 f_1
/// Rays that meet lie in one epipolar plane through 0 and T_01, with unit normal n, n . T_01 = 0.
/// The angle between a unit bearing and the plane is asin|n . f|, so the L2 method picks
///   n* = argmin_{|n| = 1, n . T_01 = 0}  (n . a)^2 + (n . b)^2
/// i.e. it minimizes the sum of the squared sines of the two angular corrections. With an
/// orthonormal basis E = [e1 e2] of the plane orthogonal to T_01, n = E c, and c is the
/// eigenvector of the smallest eigenvalue of the 2x2 matrix M^T M, M = [a^T E; b^T E] (closed
/// form, no iteration). The corrected bearings are the projections onto that plane,
///   a' = normalize(a - (n . a) n),  b' = normalize(b - (n . b) n),
/// which satisfy the epipolar constraint a' . (T_01 x b') = 0 exactly, so the two corrected rays
/// meet. Their ray lengths follow from l_0 a' = T_01 + l_1 b' by cross products, w = a' x b':
///   l_0 = (T_01 x b') . w / |w|^2,   l_1 = (T_01 x a') . w / |w|^2,
/// and X_0 is the mean of the two (coincident, up to rounding) ray points.
///
/// Why L2 rather than L-infinity: the pixel noise of the simulation (docs/design.md section 4) is
/// i.i.d. Gaussian in both views, and for small angles the sum of squared sines is the sum of
/// squared angular errors, so the L2 solution is the (approximate) maximum-likelihood two-view
/// point, consistent with the least-squares refinement below and with the smoother's reprojection
/// residuals. L-infinity (equal correction in both views) is cheaper but not the ML choice.
///
/// Checks (the paper's post-triangulation tests, thresholds as options): cheirality, both ray
/// lengths l_0, l_1 > 0 (this also rejects rays that diverge); the parallax angle between the
/// corrected rays, atan2(|a' x b'|, a' . b'), at least min_parallax_rad; the larger of the two
/// angular corrections at most max_angular_error_rad; and the depths z (the z coordinates in
/// cameras 0 and 1) within [min_depth, max_depth].
///
/// Multi-view refinement
/// ---------------------
/// A track seen by cameras with known poses g_sc_i and pixels uv_i. The point is anchored in
/// camera a: X_a = (alpha, beta, 1) / rho, i.e. alpha = x/z, beta = y/z, rho = 1/z of X_a. For
/// camera i, with g_ia = g_sc_i^-1 g_sc_a = (R_ia, T_ia),
///   X_i = R_ia X_a + T_ia = (1 / rho) h_i,   h_i = R_ia (alpha, beta, 1)^T + rho T_ia,
/// and since the pinhole projection is scale invariant, uv_i = pi(h_i) (for rho > 0, h_i.z > 0):
///   d uv_i / d(alpha, beta, rho) = d pi / d h (h_i) * [R_ia e_x, R_ia e_y, T_ia].
/// Gauss-Newton minimizes sum_i |pi(h_i) - uv_i|^2 / sigma_px^2 with a step-halving line search
/// that keeps rho > 0 and every h_i.z > 0; it converges when the predicted decrease of the step,
/// delta^T H delta (H = sum J_i^T J_i / sigma_px^2, chi-square units), falls below 1e-10, i.e.
/// the step is below 1e-5 of the estimate's standard deviation. The covariance is H^-1 at the
/// solution (first order), and that of X_s is propagated through X_s = g_sc_a X_a.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/so3.h"

namespace viomc::estimators {

/// Thresholds of the two-view triangulation checks.
struct TriangulationOptions {
  /// Smallest parallax between the corrected rays, rad, [0, pi). The default, 1 degree, gives
  /// ~30% relative depth std at 1 px noise with fx = 275 (depth std ~ sqrt(2) sigma_ang /
  /// parallax).
  double min_parallax_rad = 0.017453292519943295;
  /// Largest angular correction of either bearing, rad, (0, pi/2]. The default, 0.01 rad, is
  /// ~2.75 px at fx = 275, about 2.75 sigma of a 1 px pixel noise.
  double max_angular_error_rad = 0.01;
  /// Smallest accepted depth (z in either camera), m, [0, max_depth).
  double min_depth = 0.1;
  /// Largest accepted depth (z in either camera), m, (min_depth, 1e12].
  double max_depth = 1000.0;

  /// True when every field is usable; otherwise says why, naming the field.
  bool IsValid(std::string* why) const;
};

/// The thresholds an estimator uses: its parallax (deg) and depth options, and corrections of
/// at most ~5 pixel sigmas (larger ones are outliers or misattributions), clamped to
/// [1e-4, pi/2] rad so that any valid assumed sigma gives valid options.
TriangulationOptions EstimatorTriangulationOptions(double min_parallax_deg, double min_depth,
                                                   double max_depth, double sigma_px, double fx);

/// The result of TriangulateTwoView. When ok is false, reason says which check failed and the
/// geometric fields hold what was computed up to that check (zeros before it).
struct TwoViewTriangulation {
  bool ok = false;
  std::string reason;                             ///< why it failed; "" when ok
  core::Vec3 X_0 = core::Vec3::Zero();            ///< the point in frame 0, m
  double depth_0 = 0.0;                           ///< z of the point in camera 0, m
  double depth_1 = 0.0;                           ///< z of the point in camera 1, m
  double parallax_rad = 0.0;                      ///< angle between the corrected rays, rad
  double angular_error_rad = 0.0;                 ///< max of the two corrections, rad
  double angular_error_0_rad = 0.0;               ///< correction of f_0, rad
  double angular_error_1_rad = 0.0;               ///< correction of f_1, rad
  core::Vec3 f_0_corrected = core::Vec3::Zero();  ///< corrected unit bearing, frame 0
  core::Vec3 f_1_corrected = core::Vec3::Zero();  ///< corrected unit bearing, frame 1
};

/// Optimal L2 angular two-view triangulation (see the file comment). f_0, f_1 need not be unit
/// (they are normalized); g_01 maps frame-1 coordinates into frame 0. Throws core::InvalidInput
/// when the options are invalid; every geometric failure is reported in the result instead.
TwoViewTriangulation TriangulateTwoView(const core::Vec3& f_0, const core::Vec3& f_1,
                                        const core::Pose& g_01,
                                        const TriangulationOptions& options);

/// One sighting of a track: the camera pose and the measured pixel.
struct Observation {
  core::Pose g_sc;                     ///< camera pose in s: X_s = R_sc X_c + T_sc
  core::Vec2 uv = core::Vec2::Zero();  ///< measured pixel, px
};

/// The result of TriangulateTrack.
struct TrackTriangulation {
  bool ok = false;
  std::string reason;                   ///< why it failed; "" when ok
  core::Vec3 X_s = core::Vec3::Zero();  ///< the point in s, m
  size_t index_0 = 0;                   ///< first observation of the pair used (the earlier one)
  size_t index_1 = 0;                   ///< second observation of the pair used
  TwoViewTriangulation pair;            ///< the two-view result, frame 0 = camera index_0
};

/// Triangulates a track from the pair of observations whose measured rays (in s) make the
/// largest angle, by TriangulateTwoView; only that pair is tried. Needs >= 2 observations
/// (otherwise reported as a failure). Throws core::InvalidInput for invalid camera or options.
TrackTriangulation TriangulateTrack(const std::vector<Observation>& observations,
                                    const core::PinholeCamera& camera,
                                    const TriangulationOptions& options);

/// Inverse depth (alpha, beta, rho) of X_a in its camera: (x/z, y/z, 1/z). Needs X_a.z() != 0.
core::Vec3 PointToInverseDepth(const core::Vec3& X_a);

/// X_s = g_sa (alpha, beta, 1) / rho. d_X_s_d_inverse_depth, if given, receives
///   R_sa [[1/rho, 0, -alpha/rho^2], [0, 1/rho, -beta/rho^2], [0, 0, -1/rho^2]].
core::Vec3 InverseDepthToPoint(const core::Vec3& inverse_depth, const core::Pose& g_sa,
                               core::Mat3* d_X_s_d_inverse_depth = nullptr);

/// Pixel of the anchored inverse-depth point in camera i, uv = pi(R_ia (alpha, beta, 1) + rho T_ia)
/// with g_ia = (R_ia, T_ia) mapping anchor coordinates into camera i. d_uv_d_inverse_depth, if
/// given, receives the 2x3 derivative. Valid while the point is in front (the z of h > 0).
core::Vec2 ProjectInverseDepth(const core::Vec3& inverse_depth, const core::Pose& g_ia,
                               const core::PinholeCamera& camera,
                               Eigen::Matrix<double, 2, 3>* d_uv_d_inverse_depth = nullptr);

/// The result of RefineInverseDepth.
struct RefinedPoint {
  bool converged = false;
  std::string reason;                                        ///< why not converged; "" if it did
  core::Vec3 X_s = core::Vec3::Zero();                       ///< the point in s, m
  core::Mat3 covariance_X_s = core::Mat3::Zero();            ///< its covariance, m^2
  core::Vec3 inverse_depth = core::Vec3::Zero();             ///< (alpha, beta, rho) in the anchor
  core::Mat3 covariance_inverse_depth = core::Mat3::Zero();  ///< its covariance (rho in 1/m)
  int iterations = 0;                                        ///< Gauss-Newton steps taken
  double rms_px = 0.0;                                       ///< RMS pixel residual per axis, px
};

/// Gauss-Newton on the inverse depth anchored in observations[anchor] (file comment), starting
/// from initial_X_s, with pixel noise sigma_px (px, > 0) for the covariance. Throws
/// core::InvalidInput for fewer than 2 observations, anchor out of range, sigma_px <= 0,
/// max_iterations < 1 or an invalid camera; an initial point behind the anchor, a degenerate
/// geometry or the iteration limit are reported as not converged.
RefinedPoint RefineInverseDepth(const std::vector<Observation>& observations, size_t anchor,
                                const core::Vec3& initial_X_s, const core::PinholeCamera& camera,
                                double sigma_px, int max_iterations = 10);

}  // namespace viomc::estimators
