#include "core/imu_integration.h"

namespace viomc::core {

Kinematics IntegrateImuStep(const Kinematics& x, const Vec3& gyro, const Vec3& accel, double dt,
                            const Vec3& gravity_s) {
  const Vec3 phi = gyro * dt;
  Kinematics next;
  next.R_sb = x.R_sb * Exp(phi);
  next.V_sb = x.V_sb + gravity_s * dt + x.R_sb * (LeftJacobian(phi) * accel) * dt;
  next.T_sb =
      x.T_sb + x.V_sb * dt + 0.5 * dt * dt * gravity_s + x.R_sb * (Gamma2(phi) * accel) * (dt * dt);
  return next;
}

}  // namespace viomc::core
