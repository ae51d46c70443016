/// Feature initialization outside the EKF state (docs/design.md section 5.1): each track not in the
/// state is a candidate; once two of its views have enough parallax, the two-view angular-error
/// triangulation (estimators/triangulation.h) starts a per-feature 3x3 "subfilter" on
/// p = (x/z, y/z, log z) in the camera of its first view, which every later view updates with the
/// camera poses held fixed at the EKF's estimates. The EKF takes the qualified candidates in the
/// order of EkfOptions::candidate_order. For the joint insertion each candidate also keeps its
/// sightings (frame, pixel) at the frames whose pose is still in the state.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <vector>

#include "core/camera.h"
#include "core/so3.h"
#include "core/types.h"
#include "estimators/ekf/ekf_options.h"
#include "estimators/triangulation.h"

namespace viomc::estimators::ekf {

/// One track's initialization state.
struct Candidate {
  int64_t track_id = 0;
  int64_t first_frame = 0;           ///< frame counter of its first view
  int64_t last_frame = 0;            ///< frame counter of its newest view
  std::vector<Observation> pending;  ///< views kept until triangulation succeeds
  bool initialized = false;
  core::Pose g_sc0;                   ///< camera pose of the first view (fixed)
  core::Vec3 p = core::Vec3::Zero();  ///< (x/z, y/z, log z) in camera 0
  core::Mat3 P = core::Mat3::Zero();  ///< its covariance
  int updates = 0;                    ///< subfilter updates applied
  int64_t rejections = 0;             ///< subfilter measurements gated out
  /// Joint insertion: its pixels at frames whose pose is (still) in the state, oldest first.
  std::vector<std::pair<int64_t, core::Vec2>> sightings;
};

/// The candidates of every track that is not (yet) in the state.
class FeatureInitializer {
 public:
  FeatureInitializer(const EkfOptions& options, const core::PinholeCamera& camera, double sigma_px);

  /// Adds one frame's views (camera pose g_sc, the EKF's estimate) of tracks not in the state;
  /// candidates missing from the frame (ended tracks) are dropped.
  void AddFrame(int64_t frame, const core::Pose& g_sc,
                const std::vector<core::FeatureObservation>& observations);

  /// Track ids of the qualified candidates in the order of options.candidate_order: most
  /// confident depth first, or oldest first (ties by track id).
  std::vector<int64_t> Ready() const;

  /// Joint insertion: keeps only the sightings at these frames (sorted), the poses in the state.
  void KeepSightings(const std::vector<int64_t>& frames);

  /// The candidate of a track (must exist).
  const Candidate& Get(int64_t track_id) const { return candidates_.at(track_id); }

  /// Forgets a track (it entered the state or was rejected).
  void Remove(int64_t track_id) { candidates_.erase(track_id); }

  /// Number of candidates.
  size_t size() const { return candidates_.size(); }

 private:
  void Triangulate(Candidate* c) const;
  void Update(Candidate* c, const core::Pose& g_sc, const core::Vec2& uv) const;

  EkfOptions options_;
  core::PinholeCamera camera_;
  double sigma_px_;
  TriangulationOptions triangulation_;
  std::map<int64_t, Candidate> candidates_;  // ordered: deterministic iteration
};

/// p = (x/z, y/z, log z) of X_c, and d p / d X_c if asked for.
core::Vec3 LogDepthParameters(const core::Vec3& X_c, core::Mat3* d_p_d_X_c = nullptr);

/// X_c = e^w (x, y, 1) of p = (x, y, w), and d X_c / d p if asked for.
core::Vec3 PointOfLogDepth(const core::Vec3& p, core::Mat3* d_X_c_d_p = nullptr);

}  // namespace viomc::estimators::ekf
