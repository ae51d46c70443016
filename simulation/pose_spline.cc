#include "simulation/pose_spline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/imu_integration.h"
#include "core/text_io.h"
#include "core/time.h"
#include "core/validation.h"

namespace viomc::simulation {
namespace {

/// The cumulative basis b1..b3 of the file comment and its first and second u-derivatives.
struct Basis {
  double b[4], d1[4], d2[4];  // index 1..3 used
  explicit Basis(double u) {
    const double u2 = u * u, u3 = u2 * u;
    b[1] = (5.0 + 3.0 * u - 3.0 * u2 + u3) / 6.0;
    b[2] = (1.0 + 3.0 * u + 3.0 * u2 - 2.0 * u3) / 6.0;
    b[3] = u3 / 6.0;
    d1[1] = (3.0 - 6.0 * u + 3.0 * u2) / 6.0;
    d1[2] = (3.0 + 6.0 * u - 6.0 * u2) / 6.0;
    d1[3] = 0.5 * u2;
    d2[1] = u - 1.0;
    d2[2] = 1.0 - 2.0 * u;
    d2[3] = u;
  }
};

}  // namespace

PoseSpline::PoseSpline(double t0_s, double knot_spacing_s, std::vector<core::Pose> control)
    : t0_s_(t0_s), dk_s_(knot_spacing_s), control_(std::move(control)) {
  if (control_.size() < 4 || !(dk_s_ > 0.0)) {
    throw core::InvalidInput("a cubic B-spline needs at least 4 control poses and a knot spacing "
                             "> 0");
  }
}

PoseSpline PoseSpline::Through(const std::vector<core::StampedPose>& poses,
                               double knot_spacing_s) {
  if (poses.size() < 2 || !(knot_spacing_s > 0.0)) {
    throw core::InvalidInput("the trajectory needs at least 2 poses and a knot spacing > 0");
  }
  const double t0 = poses.front().t_s, span = poses.back().t_s - t0;
  const size_t knots = static_cast<size_t>(std::floor(span / knot_spacing_s * (1 + 1e-9))) + 1;
  if (knots < 4) {
    throw core::InvalidInput("the poses span " + core::FormatNumber(span) +
                             " s: fewer than 4 knots at a spacing of " +
                             core::FormatNumber(knot_spacing_s) + " s");
  }
  std::vector<core::Pose> control(knots);
  size_t j = 0;  // poses[j].t_s <= t < poses[j + 1].t_s
  for (size_t i = 0; i < knots; ++i) {
    const double t = std::min(t0 + static_cast<double>(i) * knot_spacing_s, poses.back().t_s);
    while (j + 2 < poses.size() && poses[j + 1].t_s <= t) ++j;
    const core::StampedPose& a = poses[j];
    const core::StampedPose& b = poses[j + 1];
    if (!(b.t_s > a.t_s)) {
      throw core::InvalidInput("two poses share the time stamp " + core::FormatNumber(a.t_s) +
                               " s");
    }
    const double s = std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
    control[i].T = a.g.T + s * (b.g.T - a.g.T);
    control[i].R = a.g.R * core::Exp(s * core::Log(a.g.R.transpose() * b.g.R));
  }
  return PoseSpline(t0, knot_spacing_s, std::move(control));
}

double PoseSpline::BeginS() const { return t0_s_ + dk_s_; }

double PoseSpline::EndS() const {
  return t0_s_ + static_cast<double>(control_.size() - 2) * dk_s_;
}

SplineState PoseSpline::Evaluate(double t_s) const {
  const double x = (std::clamp(t_s, BeginS(), EndS()) - t0_s_) / dk_s_;
  // Segment i in [1, M-3]: the last segment also takes t = tau_M-2 (u = 1).
  const size_t i = std::clamp<size_t>(static_cast<size_t>(std::floor(x)), 1, control_.size() - 3);
  const double u = x - static_cast<double>(i);
  const Basis basis(u);
  SplineState s;
  s.T_sb = control_[i - 1].T;
  s.R_sb = control_[i - 1].R;
  Vec3 omega = Vec3::Zero();
  for (int j = 1; j <= 3; ++j) {
    const core::Pose& prev = control_[i - 2 + j];
    const core::Pose& next = control_[i - 1 + j];
    const Vec3 dT = next.T - prev.T;
    s.T_sb += basis.b[j] * dT;
    s.V_sb += basis.d1[j] * dT;
    s.A_sb += basis.d2[j] * dT;
    const Vec3 W = core::Log(prev.R.transpose() * next.R);
    const Mat3 step = core::Exp(basis.b[j] * W);
    s.R_sb = s.R_sb * step;
    omega = step.transpose() * omega + basis.d1[j] * W;
  }
  s.V_sb /= dk_s_;
  s.A_sb /= dk_s_ * dk_s_;
  s.omega_b = omega / dk_s_;
  return s;
}

const core::OptionTable<SplineTrajectoryOptions>& SplineTrajectoryOptions::Table() {
  using O = SplineTrajectoryOptions;
  static const core::OptionTable<O> table = {
      {"knot-spacing", &O::knot_spacing_s, core::NonNegative(),
       "--trajectory: B-spline knot spacing, s (0 = the poses' median spacing)"},
      {"time-offset", &O::start_offset_s, core::NonNegative(),
       "--trajectory: skip this much of the spline's start, s"},
      {"keep-duration", &O::duration_s, core::NonNegative(),
       "--trajectory: keep this much after the offset, s (0 = all)"},
      {"cloud-margin", &O::cloud_margin_m, core::Positive(),
       "--trajectory: points fill the path's bounding box grown by this, m"},
  };
  return table;
}

bool SplineTrajectoryOptions::IsValid(std::string* why) const {
  return core::CheckOptions(Table(), *this, why);
}

double MedianSpacing(const std::vector<core::StampedPose>& poses) {
  std::vector<double> spacing;
  for (size_t k = 1; k < poses.size(); ++k) {
    const double d = poses[k].t_s - poses[k - 1].t_s;
    if (d > 0.0) spacing.push_back(d);
  }
  if (spacing.empty()) return 0.0;
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  return spacing[spacing.size() / 2];
}

std::vector<TrajectorySample> SampleSplineTrajectory(const PoseSpline& spline,
                                                     const SplineTrajectoryOptions& options) {
  const double dt = core::ToSeconds(core::kImuPeriodNs);
  const double start = spline.BeginS() + options.start_offset_s;
  double available = spline.EndS() - start;
  if (options.duration_s > 0.0) available = std::min(available, options.duration_s);
  const int64_t n = available > 0.0 ? static_cast<int64_t>(std::floor(available / dt * (1 + 1e-9))) : 0;
  if (n < 2) {
    throw core::InvalidInput("the trajectory leaves fewer than 2 IMU ticks after the start "
                             "offset (spline from " +
                             core::FormatNumber(spline.BeginS()) + " to " +
                             core::FormatNumber(spline.EndS()) + " s)");
  }
  std::vector<TrajectorySample> out(n + 1);
  const SplineState first = spline.Evaluate(start);
  core::Kinematics x{first.R_sb, first.T_sb, first.V_sb};
  for (int64_t k = 0; k <= n; ++k) {
    TrajectorySample& s = out[k];
    s.t_ns = k * core::kImuPeriodNs;
    s.R_sb = x.R_sb;
    s.T_sb = x.T_sb;
    s.V_sb = x.V_sb;
    // The last sample's inputs are never integrated: the spline's at its time.
    const double t_next = start + static_cast<double>(std::min(k + 1, n)) * dt;
    const SplineState next = spline.Evaluate(t_next);
    if (k < n) {
      s.gyro_b = core::Log(x.R_sb.transpose() * next.R_sb) / dt;
      s.accel_b = core::LeftJacobianInverse(s.gyro_b * dt) * x.R_sb.transpose() *
                  ((next.V_sb - x.V_sb - options.gravity_s * dt) / dt);
    } else {
      s.gyro_b = next.omega_b;
      s.accel_b = next.R_sb.transpose() * (next.A_sb - options.gravity_s);
    }
    s.omega_s = x.R_sb * s.gyro_b;
    s.alpha_s = x.R_sb * s.accel_b + options.gravity_s;
    if (k == n) break;
    x = core::IntegrateImuStep(x, s.gyro_b, s.accel_b, dt, options.gravity_s);
  }
  return out;
}

void FitPointCloudBox(const std::vector<TrajectorySample>& trajectory, double margin_m,
                      PointCloudOptions* points) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const TrajectorySample& s : trajectory) {
    lo = lo.cwiseMin(s.T_sb);
    hi = hi.cwiseMax(s.T_sb);
  }
  points->box_min = lo - Vec3::Constant(margin_m);
  points->box_max = hi + Vec3::Constant(margin_m);
}

}  // namespace viomc::simulation
