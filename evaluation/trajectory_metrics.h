/// Trajectory accuracy: ATE, RPE, scale factor and the Sim(3) scale, with evo's definitions
/// (`evo_ape -a`, `evo_rpe --all_pairs`), so the numbers agree with evo on the same TUM files.
///
/// Notation: Q_i the reference (ground-truth) pose, P_i the estimate pose after alignment, both
/// g_sb, at the i-th matched stamp.
///   ATE translation  e_i = |T(P_i) - T(Q_i)|                               m
///   ATE rotation     a_i = angle(R(P_i)^-1 R(Q_i))                         deg
///   RPE              E_ij = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) for the pairs (i, j) below;
///                    translation |T(E_ij)| (m), rotation angle(R(E_ij)) (deg)
/// with the statistics of statistics.h (rmse, mean, median, population std, min, max). As in
/// evo_rpe, the estimate is aligned before the RPE too; a rigid alignment leaves the RPE
/// unchanged, a Sim(3) one scales its translations.
///
/// RPE pairs ("all pairs" mode, one pair per start index i at most):
///   frames   (i, i + d) for every i with i + d < n                          (evo -u f)
///   metres   j such that the path length L(i, j) = sum_{k=i}^{j-1} |T_k+1 - T_k| is nearest
///            to d, found by evo's bounded binary search over j, accepted when
///            |L(i, j) - d| <= tol * d                                        (evo -u m)
///   seconds  the same search with L(i, j) = t_j - t_i and the tolerance
///            min(tol * d, dt_med / 2), dt_med the median stamp spacing (evo has no time unit;
///            the half-spacing cap makes it equal the frames unit with d / dt frames on a
///            uniform rate, instead of accepting shorter pairs near the end)
/// The path length is measured on the estimate (after alignment) unless pairs_from_reference,
/// as evo does (its --pairs_from_reference flag).
///
/// RPE pairs ("spaced" mode, evo's default without --all_pairs): anchor ids a_0 < a_1 < ..., and
/// the pairs (a_0, a_1), (a_1, a_2), ...
///   frames   a_k = k d for k d < n                                           (evo -u f)
///   metres   walk i = 0 .. n-1 accumulating s += |T_i - T_i-1| (0 at i = 0); each time s >= d,
///            i is an anchor and s = 0. Index 0 is not an anchor (as in evo)  (evo -u m)
///   seconds  a_0 = 0; then i is the next anchor when t_i - t_prev >= d - c, c = min(tol * d,
///            dt_med / 2) (not in evo; on a uniform rate it equals frames with d / dt frames)
/// The tolerance plays no part for frames and metres, as in evo.
///
/// Scale factor (paper eq. scale_def):
///   rho = mean over frames t with |T(t) - mean T| > min_norm of |T_hat(t) - mean T_hat| / |T(t) -
///   mean T|
/// on the unaligned estimate (rho is invariant to a rigid motion of the estimate).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/so3.h"
#include "core/tum_io.h"
#include "evaluation/alignment.h"
#include "evaluation/association.h"
#include "evaluation/statistics.h"

namespace viomc::evaluation {

/// Two trajectories at matched stamps: reference[i] and estimate[i] belong together.
struct MatchedTrajectories {
  std::vector<double> t_s;  ///< the reference stamps, s
  std::vector<core::Pose> reference;
  std::vector<core::Pose> estimate;

  size_t size() const { return t_s.size(); }
};

/// The matched pairs of AssociateByTime, in order.
MatchedTrajectories MatchTrajectories(const std::vector<core::StampedPose>& reference,
                                      const std::vector<core::StampedPose>& estimate,
                                      const AssociationOptions& options = {});

/// Absolute trajectory error of an (already aligned) estimate.
struct AteResult {
  ErrorStatistics translation;             ///< m
  ErrorStatistics rotation_deg;            ///< deg
  std::vector<double> translation_errors;  ///< e_i per matched frame, m

  /// Two lines: translation and rotation statistics.
  std::string BriefReport() const;
};

/// The ATE of estimate against reference (same size).
AteResult ComputeAte(const std::vector<core::Pose>& reference,
                     const std::vector<core::Pose>& estimate);

/// Unit of the RPE distance d.
enum class DeltaUnit { kFrames, kSeconds, kMeters };

/// "f", "s" or "m".
const char* DeltaUnitName(DeltaUnit unit);

/// Parses "f", "s" or "m"; false (unit untouched) otherwise.
bool ParseDeltaUnit(std::string_view name, DeltaUnit* unit);

/// Which pairs the RPE takes (see the file comment).
enum class PairSelection {
  kAll,     ///< one pair per start index (evo --all_pairs)
  kSpaced,  ///< consecutive anchors spaced d apart (evo's default)
};

/// "all" or "spaced".
const char* PairSelectionName(PairSelection selection);

/// Parses "all" or "spaced"; false (selection untouched) otherwise.
bool ParsePairSelection(std::string_view name, PairSelection* selection);

/// Options of the RPE.
struct RpeOptions {
  double delta = 1.0;                    ///< pair distance in `unit`; > 0, an integer for frames
  DeltaUnit unit = DeltaUnit::kSeconds;  ///< default 1 s (25 frames at the camera rate)
  double relative_tolerance =
      0.1;  ///< accepted |L - d| / d for seconds and metres, [0, 1] (evo's 0.1)
  bool pairs_from_reference = false;  ///< measure L on the reference instead of the estimate
  PairSelection pairs = PairSelection::kAll;  ///< all (evo --all_pairs) or spaced (evo default)

  /// True when the options are usable; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// The index pairs (i, j) of the file comment for poses (and their stamps).
std::vector<std::pair<size_t, size_t>> RpePairs(const std::vector<double>& t_s,
                                                const std::vector<core::Pose>& poses,
                                                const RpeOptions& options);

/// Relative pose error.
struct RpeResult {
  ErrorStatistics translation;   ///< m
  ErrorStatistics rotation_deg;  ///< deg
  std::vector<std::pair<size_t, size_t>> pairs;

  /// Two lines: translation and rotation statistics.
  std::string BriefReport() const;
};

/// The RPE of an (already aligned) estimate; empty statistics (count 0, NaN) when no pair exists.
RpeResult ComputeRpe(const MatchedTrajectories& matched, const std::vector<core::Pose>& estimate,
                     const RpeOptions& options);

/// rho of the file comment; NaN when no frame's centered reference norm exceeds min_norm_m.
/// frames_used, if given, receives the number of frames in the mean.
double ScaleFactor(const std::vector<core::Pose>& reference,
                   const std::vector<core::Pose>& estimate, double min_norm_m = 0.1,
                   size_t* frames_used = nullptr);

/// Everything `viomc eval` computes.
struct EvaluationOptions {
  AssociationOptions association;
  AlignmentOptions alignment;
  RpeOptions rpe;
  double scale_min_norm_m = 0.1;  ///< min centered reference norm for rho, m, >= 0

  /// True when the options are usable; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// The evaluation of one estimate against its reference.
struct TrajectoryEvaluation {
  size_t matched = 0;    ///< associated stamps
  Similarity alignment;  ///< the alignment applied (identity for none)
  AteResult ate;
  RpeResult rpe;
  double scale_factor = 0.0;  ///< rho
  double sim3_scale = 0.0;    ///< Umeyama Sim(3) scale on all matched frames (NaN if degenerate)

  /// A short human-readable summary (several lines).
  std::string BriefReport() const;
};

/// Associates, aligns, and computes ATE, RPE, rho and the Sim(3) scale. Throws
/// core::InvalidInput when the options are invalid, no stamps match, or the alignment is
/// degenerate.
TrajectoryEvaluation EvaluateTrajectory(const std::vector<core::StampedPose>& reference,
                                        const std::vector<core::StampedPose>& estimate,
                                        const EvaluationOptions& options = {});

}  // namespace viomc::evaluation
