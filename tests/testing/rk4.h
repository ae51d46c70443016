/// The test suite's independent IMU integrator: classical RK4 on the continuous-time kinematics,
/// sharing nothing with core::IntegrateImuStep (no Exp, no Jacobians of SO(3)).
#pragma once

#include <algorithm>
#include <vector>

#include "core/imu_integration.h"
#include "core/so3.h"

namespace viomc::testing {

/// RK4 on R' = R Hat(w), V' = R a + gravity_s, T' = V with body rate w and specific force a
/// held over dt, in n substeps: global error O((|w| dt / n)^4) relative, plus rounding. R drifts
/// off SO(3) at that order; callers that chain many steps project it (core::NearestRotation).
inline core::Kinematics Rk4(core::Kinematics x, const core::Vec3& w, const core::Vec3& a, double dt,
                            const core::Vec3& gravity_s, int n) {
  const double h = dt / n;
  struct D {
    core::Mat3 R;
    core::Vec3 V, T;
  };
  auto deriv = [&](const core::Mat3& R, const core::Vec3& V) {
    return D{R * core::Hat(w), R * a + gravity_s, V};
  };
  for (int i = 0; i < n; ++i) {
    const D k1 = deriv(x.R_sb, x.V_sb);
    const D k2 = deriv(x.R_sb + 0.5 * h * k1.R, x.V_sb + 0.5 * h * k1.V);
    const D k3 = deriv(x.R_sb + 0.5 * h * k2.R, x.V_sb + 0.5 * h * k2.V);
    const D k4 = deriv(x.R_sb + h * k3.R, x.V_sb + h * k3.V);
    x.R_sb += h / 6 * (k1.R + 2 * k2.R + 2 * k3.R + k4.R);
    x.V_sb += h / 6 * (k1.V + 2 * k2.V + 2 * k3.V + k4.V);
    x.T_sb += h / 6 * (k1.T + 2 * k2.T + 2 * k3.T + k4.T);
  }
  return x;
}

/// The largest differences of an RK4 integration from a ground truth.
struct Rk4Deviation {
  double position = 0.0;  ///< m
  double velocity = 0.0;  ///< m/s
  double rotation = 0.0;  ///< rad
};

/// Integrates the IMU (gyro_b, accel_b) of samples[k] over [t_k, t_k+1) from samples[0] with
/// Rk4 (n substeps per tick of dt, rotation projected after each) and returns its largest
/// differences from samples[k+1] (R_sb, T_sb, V_sb).
template <class Sample>
Rk4Deviation MaxRk4Deviation(const std::vector<Sample>& samples, double dt,
                             const core::Vec3& gravity_s, int n) {
  Rk4Deviation d;
  if (samples.empty()) return d;
  core::Kinematics x{samples[0].R_sb, samples[0].T_sb, samples[0].V_sb};
  for (size_t k = 0; k + 1 < samples.size(); ++k) {
    x = Rk4(x, samples[k].gyro_b, samples[k].accel_b, dt, gravity_s, n);
    x.R_sb = core::NearestRotation(x.R_sb);
    d.position = std::max(d.position, (x.T_sb - samples[k + 1].T_sb).norm());
    d.velocity = std::max(d.velocity, (x.V_sb - samples[k + 1].V_sb).norm());
    d.rotation =
        std::max(d.rotation, core::Log(x.R_sb.transpose() * samples[k + 1].R_sb).norm());
  }
  return d;
}

}  // namespace viomc::testing
