#include "simulation/trajectory.h"

#include <cmath>

#include "core/imu_integration.h"
#include "core/time.h"
#include "core/validation.h"

namespace viomc::simulation {

const core::OptionTable<TrajectoryOptions>& TrajectoryOptions::Table() {
  using core::NonNegative;
  using O = TrajectoryOptions;
  static const core::OptionTable<TrajectoryOptions> table = {
      {"duration", &O::duration_s, core::InRange(1e-3, 3600.0),
       "trajectory length, s (whole 2.5 ms ticks)"},
      {"sigma-alpha", &O::sigma_alpha, NonNegative(),
       "per-tick random-walk step of the linear acceleration, m/s^2"},
      {"sigma-omega", &O::sigma_omega, NonNegative(),
       "per-tick random-walk step of the angular velocity, rad/s"},
      {"brake-accel", &O::brake_accel, NonNegative(),
       "position guard: inward acceleration when a wall is within braking distance, m/s^2 "
       "(0: the flip rule alone)"},
  };
  return table;
}

bool TrajectoryOptions::IsValid(std::string* why) const {
  if (!core::CheckOptions(Table(), *this, why)) return false;
  const double ticks = duration_s * core::kNsPerSecond / core::kImuPeriodNs;
  if (std::abs(ticks - std::round(ticks)) > 1e-6) {
    if (why) *why = "duration must be a whole number of 2.5 ms IMU ticks";
    return false;
  }
  if (!core::CheckPositive("angle-bound", angle_bound, why)) return false;
  for (int i = 0; i < 3; ++i) {
    if (!(velocity_min[i] < velocity_max[i] && position_min[i] < position_max[i])) {
      if (why) *why = "trajectory bounds must satisfy min < max";
      return false;
    }
  }
  if (!gravity_s.allFinite()) {
    if (why) *why = "gravity must be finite";
    return false;
  }
  return true;
}

int64_t TrajectoryOptions::NumTicks() const {
  return static_cast<int64_t>(std::llround(duration_s * core::kNsPerSecond / core::kImuPeriodNs));
}

namespace {

/// The flip rule: a component beyond [lo, hi] whose input points further out changes sign.
void FlipOutward(const Vec3& value, const Vec3& lo, const Vec3& hi, Vec3* input) {
  for (int i = 0; i < 3; ++i) {
    if ((value[i] > hi[i] && (*input)[i] > 0.0) || (value[i] < lo[i] && (*input)[i] < 0.0)) {
      (*input)[i] = -(*input)[i];
    }
  }
}

/// The position guard: a component that cannot stop before its bound at deceleration `brake`
/// gets at least `brake` of inward acceleration.
void GuardPosition(const Vec3& T, const Vec3& V, const Vec3& lo, const Vec3& hi, double brake,
                   Vec3* alpha) {
  if (brake <= 0.0) return;
  for (int i = 0; i < 3; ++i) {
    const double stop = T[i] + V[i] * std::abs(V[i]) / (2.0 * brake);
    if (V[i] > 0.0 && stop > hi[i]) (*alpha)[i] = std::min((*alpha)[i], -brake);
    if (V[i] < 0.0 && stop < lo[i]) (*alpha)[i] = std::max((*alpha)[i], brake);
  }
}

}  // namespace

std::vector<TrajectorySample> SimulateTrajectory(const TrajectoryOptions& options,
                                                 core::RandomStream* rng) {
  const int64_t n = options.NumTicks();
  const double dt = core::ToSeconds(core::kImuPeriodNs);
  const Vec3 angle_hi = Vec3::Constant(options.angle_bound), angle_lo = -angle_hi;
  std::vector<TrajectorySample> out(n + 1);
  core::Kinematics x;  // T = 0, R = I, V = 0
  Vec3 alpha = Vec3::Zero(), omega = Vec3::Zero(), theta = Vec3::Zero();
  for (int64_t k = 0; k <= n; ++k) {
    TrajectorySample& s = out[k];
    s.t_ns = k * core::kImuPeriodNs;
    s.R_sb = x.R_sb;
    s.T_sb = x.T_sb;
    s.V_sb = x.V_sb;
    s.alpha_s = alpha;
    s.omega_s = omega;
    s.gyro_b = x.R_sb.transpose() * omega;
    s.accel_b = x.R_sb.transpose() * (alpha - options.gravity_s);
    if (k == n) break;
    x = core::IntegrateImuStep(x, s.gyro_b, s.accel_b, dt, options.gravity_s);
    theta += omega * dt;
    for (int i = 0; i < 3; ++i) alpha[i] += options.sigma_alpha * rng->Normal();
    for (int i = 0; i < 3; ++i) omega[i] += options.sigma_omega * rng->Normal();
    FlipOutward(x.T_sb, options.position_min, options.position_max, &alpha);
    FlipOutward(x.V_sb, options.velocity_min, options.velocity_max, &alpha);
    FlipOutward(theta, angle_lo, angle_hi, &omega);
    GuardPosition(x.T_sb, x.V_sb, options.position_min, options.position_max, options.brake_accel,
                  &alpha);
  }
  return out;
}

double PathLength(const std::vector<TrajectorySample>& trajectory) {
  double length = 0.0;
  for (size_t k = 1; k < trajectory.size(); ++k) {
    length += (trajectory[k].T_sb - trajectory[k - 1].T_sb).norm();
  }
  return length;
}

}  // namespace viomc::simulation
