/// A C2-continuous trajectory through given poses: a uniform cumulative cubic B-spline on R^3
/// for the position and one on SO(3) for the rotation, and the world trajectory sampled from it
/// (`viomc simulate --trajectory`, docs/world.md).
///
/// Knots tau_i = t0 + i dk, control poses (R_i, T_i), i = 0 .. M-1. For t in [tau_i, tau_i+1),
/// u = (t - tau_i) / dk, with the cumulative basis
///   b1(u) = (5 + 3u - 3u^2 + u^3) / 6,  b2(u) = (1 + 3u + 3u^2 - 2u^3) / 6,  b3(u) = u^3 / 6
///   T(t) = T_i-1 + sum_{j=1..3} b_j(u) (T_i-2+j - T_i-3+j)
///   R(t) = R_i-1 Exp(b1 W1) Exp(b2 W2) Exp(b3 W3),  W_j = Log(R_i-2+j^T R_i-1+j)
/// defined on [tau_1, tau_M-2]. Derivatives (d/dt = (1/dk) d/du):
///   V = dT/dt, A = d2T/dt2 from b_j', b_j''
///   body rate w_b (R^T dR/dt = Hat(w_b)): w_1 = b1' W1, w_j = Exp(b_j W_j)^T w_j-1 + b_j' W_j,
///   w_b = w_3 / dk
/// Each control pose is the input pose interpolated at its knot (linear in T, geodesic in R), so
/// the spline approximates the poses (it passes within O(dk^2 |A|) of them), it does not
/// interpolate them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/option_table.h"
#include "core/so3.h"
#include "core/tum_io.h"
#include "simulation/point_cloud.h"
#include "simulation/trajectory.h"

namespace viomc::simulation {

/// The spline's pose and its analytic derivatives at one time.
struct SplineState {
  Mat3 R_sb = Mat3::Identity();
  Vec3 T_sb = Vec3::Zero();
  Vec3 V_sb = Vec3::Zero();      ///< dT/dt, m/s
  Vec3 A_sb = Vec3::Zero();      ///< d2T/dt2, m/s^2
  Vec3 omega_b = Vec3::Zero();   ///< body rate, R^T dR/dt = Hat(omega_b), rad/s
};

/// The uniform cumulative cubic B-spline of the file comment.
class PoseSpline {
 public:
  /// Control poses at t0_s + i * knot_spacing_s; needs at least 4 and knot_spacing_s > 0.
  PoseSpline(double t0_s, double knot_spacing_s, std::vector<core::Pose> control);

  /// Control poses at knots spaced knot_spacing_s from poses.front().t_s, each the pose
  /// interpolated at its knot (the last knot at or before poses.back().t_s). Throws
  /// core::InvalidInput when fewer than 4 knots fit or two poses share a stamp.
  static PoseSpline Through(const std::vector<core::StampedPose>& poses, double knot_spacing_s);

  double BeginS() const;  ///< tau_1, the first time the spline is defined at, s
  double EndS() const;    ///< tau_M-2, the last, s

  /// The state at t_s, clamped into [BeginS(), EndS()].
  SplineState Evaluate(double t_s) const;

 private:
  double t0_s_, dk_s_;
  std::vector<core::Pose> control_;
};

/// Options of a trajectory from a pose file.
struct SplineTrajectoryOptions {
  double knot_spacing_s = 0.0;  ///< B-spline knot spacing, s, >= 0; 0 = the poses' median spacing
  double start_offset_s = 0.0;  ///< skip this much after the spline's start, s, >= 0
  double duration_s = 0.0;      ///< length kept, s, >= 0; 0 = up to the spline's end
  double cloud_margin_m = 5.0;  ///< the point box is the path's bounding box grown by this, m, > 0
  Vec3 gravity_s{0, 0, -9.81};  ///< gravity in s, m/s^2

  /// The command-line options' names, fields, ranges and help (pose_spline.cc).
  static const core::OptionTable<SplineTrajectoryOptions>& Table();
  /// True when the fields are in range; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// The median spacing of the poses' stamps (positive spacings only), s; 0 when there is none.
double MedianSpacing(const std::vector<core::StampedPose>& poses);

/// The world trajectory from the spline, one sample per IMU tick, tick 0 at the spline's
/// BeginS() + start_offset_s (t_ns counts from there). The ground truth is, as in the Brownian
/// world, the exact zero-order-hold integration (core::IntegrateImuStep) of the samples' IMU from
/// the spline's state at tick 0; the IMU of tick k is chosen so that this integration lands on
/// the spline's rotation and velocity at tick k+1 exactly:
///   gyro_b  = Log(R(t_k)^T R(t_k+1)) / dt
///   accel_b = (R_k Jl(gyro_b dt))^-1 (V(t_k+1) - V_k - gravity dt) / dt
/// which equals the analytic w_b and R^T (A - gravity) at the tick's middle to O(dt^2). The
/// position then departs from the spline by O(dt^2) per unit time (the TrajectorySpline tests
/// bound it). Throws core::InvalidInput when fewer than 2 ticks fit.
std::vector<TrajectorySample> SampleSplineTrajectory(const PoseSpline& spline,
                                                     const SplineTrajectoryOptions& options);

/// Sets the point cloud's box to the bounding box of the trajectory's positions grown by
/// margin_m on every side (margin_m > 0).
void FitPointCloudBox(const std::vector<TrajectorySample>& trajectory, double margin_m,
                      PointCloudOptions* points);

}  // namespace viomc::simulation
