/// The one interface every estimator implements, and the factory that makes them by name
/// (docs/design.md section 5). Estimators see only core types: what a real sensor stack would give
/// them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/camera.h"
#include "core/imu_noise.h"
#include "core/so3.h"
#include "core/types.h"

namespace viomc::estimators {

/// What every estimator is told about the sensors, identically.
struct SensorModel {
  core::PinholeCamera camera;
  core::Pose g_bc;                        ///< camera in body, known
  core::Vec3 gravity_s{0.0, 0.0, -9.81};  ///< m/s^2
  core::ImuNoiseDensities imu;            ///< the IMU's noise densities
  double assumed_sigma_px = 1.0;          ///< assumed pixel noise sigma-bar_p, px, (0, 100]

  /// True when every field is usable; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// One frame of a smoother's solver, for solver.csv.
struct SolverFrameLog {
  int64_t t_ns = 0;           ///< the frame's time
  int iterations = 0;         ///< solver iterations (successful and unsuccessful steps)
  double solve_time_s = 0.0;  ///< wall time of the solve
  double frame_time_s = 0.0;  ///< wall time of the whole AddFrame
  int window_states = 0;      ///< states in the window after the frame
  int landmarks = 0;          ///< landmarks in the window after the frame
  int residual_blocks = 0;    ///< residual blocks of the problem after the frame
};

/// Counters and timings of one estimator run, for the trial's record.
struct EstimatorStats {
  int64_t frames = 0;                ///< frames processed
  int features_in_state = 0;         ///< landmarks currently estimated (EKF state / SWF window)
  double features_in_state_sum = 0;  ///< sum over frames of features_in_state (for the mean)
  int64_t gating_rejections = 0;     ///< measurements rejected by a chi-square test
  int64_t features_initialized = 0;  ///< landmarks that entered the state
  double propagate_time_s = 0.0;     ///< wall time spent in AddImu
  double update_time_s = 0.0;        ///< wall time spent in AddFrame
  int64_t solver_iterations = 0;     ///< SWF: total solver iterations (0 for the EKF)
  std::vector<SolverFrameLog> solver_log;  ///< SWF: one entry per frame (empty for the EKF)

  /// Mean number of features in state per frame.
  double FeaturesInStateMean() const { return frames ? features_in_state_sum / frames : 0.0; }
  /// A few lines for a terminal.
  std::string BriefReport() const;
};

/// A causal visual-inertial estimator. Not copyable; no threads or queues inside.
///
/// The contract every estimator keeps (tests/estimators/estimator_contract_test.cc checks it for
/// each name of EstimatorNames()): started at the truth and fed noise-free IMU samples and exact
/// pixels, it follows the truth to rounding; under gross corruption (misattributed tracks, pixel
/// noise far from assumed_sigma_px) it neither crashes nor throws, and its estimate is finite or
/// shows its failure (non-finite, not positive definite or far off: what
/// experiments::RunTrial records as a divergence); the same calls give the same bits on any
/// thread; frames out of order are ignored (AddFrame); before the first frame, Latest() is the
/// prior.
class Estimator {
 public:
  virtual ~Estimator() = default;
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// Starts at x0 (x0.t_ns is the start time) with prior covariance P0 (core::NavBlock order).
  virtual void Initialize(const core::NavState& x0, const core::NavCovariance& P0) = 0;
  /// One IMU sample, held over [s.t_ns, next sample); samples come in time order.
  virtual void AddImu(const core::ImuSample& s) = 0;
  /// One frame of tracks (track id + pixel). A frame out of order is ignored (no estimate,
  /// covariance or counter changes, nothing thrown): one whose time precedes the start time or
  /// the last IMU sample's, or does not follow the previous frame's (FrameOrder says which).
  virtual void AddFrame(const core::FeatureFrame& f) = 0;
  /// The causal estimate at the newest frame (or IMU sample) with its 15x15 covariance. Before
  /// the first frame it is the prior: exactly x0 and P0 right after Initialize; after IMU
  /// samples either still x0 and P0 (the smoother) or x0 and P0 propagated through them to the
  /// last sample's time (the EKF).
  virtual core::NavEstimate Latest() const = 0;
  /// Counters and timings so far.
  virtual EstimatorStats Stats() const = 0;
  /// A smoother's estimate of the whole trial, asked for once after the last frame: one
  /// estimate per frame it took, in order, each with its marginal covariance given all the
  /// data. A causal estimator has none (the default); experiments::RunTrial judges this
  /// trajectory instead of the Latest() ones where it exists.
  virtual std::optional<std::vector<core::NavEstimate>> Smoothed() { return std::nullopt; }

 protected:
  Estimator() = default;
};

/// The order rule of Estimator::AddFrame, for estimators to share: a frame is taken when its time
/// is not before the start, not before the last IMU sample's and after the previous taken frame's.
class FrameOrder {
 public:
  /// At Initialize: only the start time counts.
  void Start(int64_t t0_ns) { earliest_ns_ = t0_ns; }
  /// At AddImu: later frames must not precede this sample.
  void Imu(int64_t t_ns) { earliest_ns_ = std::max(earliest_ns_, t_ns); }
  /// At AddFrame: true (and remembered) when a frame at t_ns is in order, false to ignore it.
  bool Take(int64_t t_ns) {
    if (t_ns < earliest_ns_) return false;
    earliest_ns_ = t_ns + 1;
    return true;
  }

 private:
  int64_t earliest_ns_ = std::numeric_limits<int64_t>::min();  ///< the earliest time taken next
};

/// Options of every estimator, one struct each (defined in their folders), plus the shared model.
struct EstimatorOptions;

/// Names MakeEstimator accepts, e.g. {"ekf", "swf"}.
std::vector<std::string> EstimatorNames();

/// The names a sweep runs when it is not told which: EstimatorNames() without the costly
/// references (`batch`).
std::vector<std::string> DefaultEstimatorNames();

/// Makes the estimator `name`; throws core::InvalidInput listing the valid names for an unknown
/// one, or naming the option for invalid options.
std::unique_ptr<Estimator> MakeEstimator(std::string_view name, const SensorModel& sensors,
                                         const EstimatorOptions& options);

}  // namespace viomc::estimators
