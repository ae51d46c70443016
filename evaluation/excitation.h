/// Minimum excitation of the motion (paper eq. minimum_excitation):
///   m(f : I) = inf_{|x| = 1} sup_{t in I} || f(t) x x ||
/// of the angular velocity, angular acceleration, angular jerk and linear jerk, over the whole
/// trajectory and over sliding windows. Zero means some direction is never excited.
#pragma once

#include <string>
#include <vector>

#include "core/types.h"

namespace viomc::evaluation {

using core::Vec3;

/// m(f : I) of the samples f. The infimum over the unit sphere is bracketed by a Fibonacci grid of
/// `grid` directions on a hemisphere (x and -x give the same value); from the best five, a
/// trust-region method on the minimax model of the near-maximal samples converges to the local
/// minimum to ~1e-12 relative. The global minimum is missed only if it lies in a basin narrower
/// than the grid spacing (~sqrt(2 pi / grid) rad). worst_direction, if given, receives the
/// minimizing x.
double MinimumExcitation(const std::vector<Vec3>& f, Vec3* worst_direction = nullptr,
                         int grid = 2000);

/// The four signals of the paper, in the spatial frame s, by finite differences of the ground
/// truth at uniform ticks dt: omega_k = Log(R_k+1 R_k^T) / dt, alpha_k = (V_k+1 - V_k) / dt,
/// angular acceleration and jerk the first and second differences of omega, linear jerk the first
/// difference of alpha.
struct ExcitationSignals {
  double dt_s = 0.0;
  std::vector<Vec3> angular_velocity;      ///< rad/s
  std::vector<Vec3> angular_acceleration;  ///< rad/s^2
  std::vector<Vec3> angular_jerk;          ///< rad/s^3
  std::vector<Vec3> linear_jerk;           ///< m/s^3
};

/// Derives the signals from ground truth at uniform time steps (at least 4 states).
ExcitationSignals SignalsFromGroundTruth(const std::vector<core::NavState>& truth);

/// Minimum excitation of one signal over the whole interval and over sliding windows.
struct SignalExcitation {
  std::string name;    ///< e.g. "angular_velocity"
  std::string unit;    ///< e.g. "rad/s"
  double whole = 0.0;  ///< m(f : whole trajectory)
  Vec3 worst_direction = Vec3::Zero();
  double window_min = 0.0, window_median = 0.0, window_max = 0.0;  ///< over the windows
  std::vector<double> windows;  ///< m(f : window w) for each window
};

/// The excitation of all four signals.
struct ExcitationReport {
  double window_s = 0.0;  ///< window length, s
  double hop_s = 0.0;     ///< window start spacing, s
  std::vector<SignalExcitation> signals;
  /// The report as JSON text (excitation.json).
  std::string ToJson() const;
  /// A short human-readable table.
  std::string BriefReport() const;
};

/// Minimum excitation over the whole trajectory and over windows of window_s seconds starting
/// every hop_s seconds (both > 0).
ExcitationReport AnalyzeExcitation(const ExcitationSignals& signals, double window_s, double hop_s);

}  // namespace viomc::evaluation
