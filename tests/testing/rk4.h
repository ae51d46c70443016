/// The test suite's independent IMU integrator: classical RK4 on the continuous-time kinematics,
/// sharing nothing with core::IntegrateImuStep (no Exp, no Jacobians of SO(3)).
#pragma once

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

}  // namespace viomc::testing
