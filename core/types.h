/// The measurement and state types every module shares: what a real sensor stack would give an
/// estimator, and what an estimator gives back.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/so3.h"

namespace viomc::core {

/// One IMU sample, held constant over [t_ns, t_ns + period) (zero-order hold in the body frame).
struct ImuSample {
  int64_t t_ns = 0;
  Vec3 gyro = Vec3::Zero();   ///< angular rate of b in b, rad/s
  Vec3 accel = Vec3::Zero();  ///< specific force R_sb^T (a_s - gravity_s) in b, m/s^2
};

/// One tracked feature in one frame.
struct FeatureObservation {
  int64_t track_id = 0;    ///< constant while the tracker follows the feature
  Vec2 uv = Vec2::Zero();  ///< pixel, px
};

/// The tracker's output for one camera frame.
struct FeatureFrame {
  int64_t t_ns = 0;
  std::vector<FeatureObservation> features;
};

/// Navigation state of the body (IMU) frame b in the spatial frame s.
struct NavState {
  int64_t t_ns = 0;
  Mat3 R_sb = Mat3::Identity();  ///< orientation: X_s = R_sb X_b + T_sb
  Vec3 T_sb = Vec3::Zero();      ///< position, m
  Vec3 V_sb = Vec3::Zero();      ///< velocity of b in s, m/s
  Vec3 b_g = Vec3::Zero();       ///< gyroscope bias, rad/s
  Vec3 b_a = Vec3::Zero();       ///< accelerometer bias, m/s^2
};

/// Navigation error-state dimension: [dtheta, dT, dV, db_g, db_a], right: R <- R Exp(dtheta).
constexpr int kNavDim = 15;
/// Offsets of the blocks of the navigation error state.
enum NavBlock : int { kRot = 0, kPos = 3, kVel = 6, kBg = 9, kBa = 12 };

/// Covariance of the navigation error state, in the order of NavBlock.
using NavCovariance = Eigen::Matrix<double, kNavDim, kNavDim>;

/// An estimator's causal estimate at one time, with its own covariance.
struct NavEstimate {
  NavState x;
  NavCovariance P = NavCovariance::Zero();
};

}  // namespace viomc::core
