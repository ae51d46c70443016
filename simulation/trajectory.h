/// The paper's sufficiently exciting trajectory: spatial linear acceleration and angular velocity
/// as random walks, kept inside bounds by sign flips (docs/design.md section 3).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/option_table.h"
#include "core/random.h"
#include "core/so3.h"

namespace viomc::simulation {

using core::Mat3;
using core::Vec3;

/// Options of the Brownian-motion trajectory; defaults are the paper's.
struct TrajectoryOptions {
  double duration_s = 80.0;       ///< length, s, in (0, 3600]; a whole number of IMU ticks
  double sigma_alpha = 0.1;       ///< per-tick random-walk step of alpha_s, m/s^2, >= 0
  double sigma_omega = 0.001;     ///< per-tick random-walk step of omega_s, rad/s, >= 0
  Vec3 velocity_min{-3, -1, -1};  ///< lower velocity bound, m/s
  Vec3 velocity_max{3, 1, 1};     ///< upper velocity bound, m/s
  Vec3 position_min{-6, -3, -3};  ///< lower translation bound, m
  Vec3 position_max{6, 3, 3};     ///< upper translation bound, m
  double angle_bound = M_PI;      ///< bound on each component of theta = int omega_s dt, rad, > 0
  /// Position guard, m/s^2, >= 0: when a component moving outward could not stop before its
  /// position bound at this deceleration (T + V |V| / (2 brake) beyond it), its acceleration is
  /// set to at least this much inward. The flip rule alone acts on the acceleration only, and a
  /// near-zero acceleration lets the path run metres past a wall; 0 gives the flip rule alone.
  double brake_accel = 5.0;
  Vec3 gravity_s{0, 0, -9.81};  ///< gravity in s, m/s^2

  /// The command-line options' names, fields, ranges and help (trajectory.cc).
  static const core::OptionTable<TrajectoryOptions>& Table();
  /// True when every field is in range; otherwise says why.
  bool IsValid(std::string* why) const;
  /// Number of IMU ticks (intervals) in the duration.
  int64_t NumTicks() const;
};

/// The ground truth at one IMU tick k (t = k * 2.5 ms).
struct TrajectorySample {
  int64_t t_ns = 0;
  Mat3 R_sb = Mat3::Identity();
  Vec3 T_sb = Vec3::Zero();
  Vec3 V_sb = Vec3::Zero();
  Vec3 alpha_s = Vec3::Zero();  ///< the acceleration input drawn for [t_k, t_k+1), m/s^2
  Vec3 omega_s = Vec3::Zero();  ///< the angular-velocity input for [t_k, t_k+1), rad/s
  Vec3 gyro_b = Vec3::Zero();   ///< true body rate R_sb^T omega_s held over the tick, rad/s
  Vec3 accel_b = Vec3::Zero();  ///< true specific force R_sb^T (alpha_s - gravity_s), m/s^2
};

/// Simulates NumTicks() + 1 samples (ticks 0..N). Tick k holds its inputs over [t_k, t_k+1); the
/// state at k+1 is core::IntegrateImuStep of the state at k with (gyro_b, accel_b), so the true
/// IMU is exactly consistent with the ground truth. Then R_k+1 = Exp(omega_s dt) R_k exactly, and
/// the spatial acceleration inside a tick is R(t) accel_b + gravity_s, which equals alpha_s at the
/// start of the tick and departs from it by at most |omega| dt |accel_b| within it.
/// The last sample's inputs are drawn but never integrated. Rules applied after each tick's draw:
/// the flip rule on position, on velocity, on theta (docs/design.md section 3), then the position
/// guard.
std::vector<TrajectorySample> SimulateTrajectory(const TrajectoryOptions& options,
                                                 core::RandomStream* rng);

/// Total distance travelled, m: the sum of |T_k+1 - T_k|.
double PathLength(const std::vector<TrajectorySample>& trajectory);

}  // namespace viomc::simulation
