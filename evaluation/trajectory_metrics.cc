#include "evaluation/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/validation.h"

namespace viomc::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegreesPerRadian = 180.0 / M_PI;

std::vector<Vec3> Positions(const std::vector<core::Pose>& poses) {
  std::vector<Vec3> X;
  X.reserve(poses.size());
  for (const core::Pose& g : poses) X.push_back(g.T);
  return X;
}

/// evo's bounded binary search for the j whose length(j) (the distance from a fixed start i,
/// monotone in j) is nearest to target within [lower, upper]. length must return 0 for j < i and
/// length(n - 1) for j >= n, as evo's arc length of the empty and of the clipped slice are.
/// Returns n when nothing is found.
template <typename Length>
size_t BoundedSearch(size_t n, const Length& length, double target, double lower, double upper) {
  long start = 0, end = static_cast<long>(n) - 1, mid = -1;
  while (start <= end) {
    mid = (start + end) / 2;
    const double value = length(mid);
    if (lower <= value && value <= upper) {
      const double residual = std::abs(value - target);
      if (std::abs(length(mid - 1) - target) <= residual) {
        end = mid - 1;  // as good one step to the left: refine there
        continue;
      }
      if (std::abs(length(mid + 1) - target) < residual) {
        start = mid + 1;  // strictly better one step to the right
        continue;
      }
      return static_cast<size_t>(mid);  // a local optimum within the bounds
    }
    if (target < value) {
      end = mid - 1;
    } else {
      start = mid + 1;
    }
  }
  return n;
}

}  // namespace

MatchedTrajectories MatchTrajectories(const std::vector<core::StampedPose>& reference,
                                      const std::vector<core::StampedPose>& estimate,
                                      const AssociationOptions& options) {
  std::vector<double> t_reference, t_estimate;
  for (const auto& p : reference) t_reference.push_back(p.t_s);
  for (const auto& p : estimate) t_estimate.push_back(p.t_s);
  const Association association = AssociateByTime(t_reference, t_estimate, options);
  MatchedTrajectories matched;
  for (size_t k = 0; k < association.size(); ++k) {
    const core::StampedPose& q = reference[association.reference_index[k]];
    matched.t_s.push_back(q.t_s);
    matched.reference.push_back(q.g);
    matched.estimate.push_back(estimate[association.estimate_index[k]].g);
  }
  return matched;
}

std::string AteResult::BriefReport() const {
  return "ATE translation (m): " + translation.BriefReport() +
         "\nATE rotation (deg):  " + rotation_deg.BriefReport();
}

AteResult ComputeAte(const std::vector<core::Pose>& reference,
                     const std::vector<core::Pose>& estimate) {
  AteResult result;
  std::vector<double> angles_deg;
  const size_t n = std::min(reference.size(), estimate.size());
  for (size_t i = 0; i < n; ++i) {
    result.translation_errors.push_back((estimate[i].T - reference[i].T).norm());
    angles_deg.push_back(kDegreesPerRadian *
                         core::RotationAngle(estimate[i].R.transpose() * reference[i].R));
  }
  result.translation = Summarize(result.translation_errors);
  result.rotation_deg = Summarize(angles_deg);
  return result;
}

const char* DeltaUnitName(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames:
      return "f";
    case DeltaUnit::kSeconds:
      return "s";
    case DeltaUnit::kMeters:
      return "m";
  }
  return "?";
}

bool ParseDeltaUnit(std::string_view name, DeltaUnit* unit) {
  for (DeltaUnit u : {DeltaUnit::kFrames, DeltaUnit::kSeconds, DeltaUnit::kMeters}) {
    if (name == DeltaUnitName(u)) {
      *unit = u;
      return true;
    }
  }
  return false;
}

bool RpeOptions::IsValid(std::string* why) const {
  if (!core::CheckPositive("delta", delta, why)) return false;
  if (unit == DeltaUnit::kFrames && (delta != std::floor(delta) || delta > 1e9)) {
    if (why) {
      *why = "delta must be an integer number of frames in [1, 1e9] (got " +
             core::FormatNumber(delta) + ")";
    }
    return false;
  }
  // Seconds and metres far beyond any trajectory only make the pair search meaningless.
  if (!core::CheckRange("delta", delta, 0.0, 1e12, why)) return false;
  if (!(relative_tolerance >= 0.0 && relative_tolerance < 1.0)) {
    if (why)
      *why = "relative_tolerance must be in [0, 1) (got " + core::FormatNumber(relative_tolerance) +
             ")";
    return false;
  }
  return true;
}

const char* PairSelectionName(PairSelection selection) {
  return selection == PairSelection::kSpaced ? "spaced" : "all";
}

bool ParsePairSelection(std::string_view name, PairSelection* selection) {
  if (name == "all") {
    *selection = PairSelection::kAll;
  } else if (name == "spaced") {
    *selection = PairSelection::kSpaced;
  } else {
    return false;
  }
  return true;
}

namespace {

/// The consecutive pairs of the anchor ids of "spaced" mode (file comment).
std::vector<std::pair<size_t, size_t>> SpacedPairs(const std::vector<double>& t_s,
                                                   const std::vector<core::Pose>& poses,
                                                   const RpeOptions& options, double tolerance) {
  const size_t n = poses.size();
  std::vector<size_t> anchors;
  if (options.unit == DeltaUnit::kFrames) {
    const size_t d = static_cast<size_t>(options.delta);
    for (size_t i = 0; i < n; i += d) anchors.push_back(i);
  } else if (options.unit == DeltaUnit::kMeters) {
    double path = 0.0;
    for (size_t i = 0; i < n; ++i) {
      if (i > 0) path += (poses[i].T - poses[i - 1].T).norm();
      if (path >= options.delta) {
        anchors.push_back(i);
        path = 0.0;
      }
    }
  } else if (n > 0) {
    anchors.push_back(0);
    for (size_t i = 1; i < n; ++i) {
      if (t_s[i] - t_s[anchors.back()] >= options.delta - tolerance) anchors.push_back(i);
    }
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t k = 1; k < anchors.size(); ++k) pairs.emplace_back(anchors[k - 1], anchors[k]);
  return pairs;
}

}  // namespace

std::vector<std::pair<size_t, size_t>> RpePairs(const std::vector<double>& t_s,
                                                const std::vector<core::Pose>& poses,
                                                const RpeOptions& options) {
  std::vector<std::pair<size_t, size_t>> pairs;
  const size_t n = poses.size();
  if (options.unit == DeltaUnit::kFrames && options.pairs == PairSelection::kAll) {
    const size_t d = static_cast<size_t>(options.delta);
    for (size_t i = 0; i + d < n; ++i) pairs.emplace_back(i, i + d);
    return pairs;
  }
  double tolerance = options.delta * options.relative_tolerance;
  if (options.unit == DeltaUnit::kSeconds) {
    std::vector<double> spacing;
    for (size_t k = 1; k < n; ++k) {
      if (t_s[k] > t_s[k - 1]) spacing.push_back(t_s[k] - t_s[k - 1]);
    }
    std::sort(spacing.begin(), spacing.end());
    if (!spacing.empty()) tolerance = std::min(tolerance, 0.5 * PercentileOfSorted(spacing, 50.0));
  }
  if (options.pairs == PairSelection::kSpaced) return SpacedPairs(t_s, poses, options, tolerance);
  // Path length along the poses: cumulative[j] - cumulative[i].
  std::vector<double> cumulative(n, 0.0);
  for (size_t k = 1; k < n; ++k) {
    cumulative[k] = cumulative[k - 1] + (poses[k].T - poses[k - 1].T).norm();
  }
  const long last = static_cast<long>(n) - 1;
  for (size_t i = 0; i < n; ++i) {
    const long start = static_cast<long>(i);
    auto length = [&](long j) {
      if (j < start) return 0.0;
      const size_t clipped = static_cast<size_t>(std::min(j, last));
      return options.unit == DeltaUnit::kSeconds ? t_s[clipped] - t_s[i]
                                                 : cumulative[clipped] - cumulative[i];
    };
    const size_t j = BoundedSearch(n, length, options.delta, options.delta - tolerance,
                                   options.delta + tolerance);
    if (j < n) pairs.emplace_back(i, j);
  }
  return pairs;
}

std::string RpeResult::BriefReport() const {
  return "RPE translation (m): " + translation.BriefReport() +
         "\nRPE rotation (deg):  " + rotation_deg.BriefReport();
}

RpeResult ComputeRpe(const MatchedTrajectories& matched, const std::vector<core::Pose>& estimate,
                     const RpeOptions& options) {
  RpeResult result;
  result.pairs =
      RpePairs(matched.t_s, options.pairs_from_reference ? matched.reference : estimate, options);
  std::vector<double> translations, angles_deg;
  for (const auto& [i, j] : result.pairs) {
    const core::Pose Q_ij = matched.reference[i].Inverse() * matched.reference[j];
    const core::Pose P_ij = estimate[i].Inverse() * estimate[j];
    const core::Pose E = Q_ij.Inverse() * P_ij;
    translations.push_back(E.T.norm());
    angles_deg.push_back(kDegreesPerRadian * core::RotationAngle(E.R));
  }
  result.translation = Summarize(translations);
  result.rotation_deg = Summarize(angles_deg);
  return result;
}

double ScaleFactor(const std::vector<core::Pose>& reference,
                   const std::vector<core::Pose>& estimate, double min_norm_m,
                   size_t* frames_used) {
  const size_t n = std::min(reference.size(), estimate.size());
  if (frames_used) *frames_used = 0;
  if (n == 0) return kNaN;
  Vec3 mean_ref = Vec3::Zero(), mean_est = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) {
    mean_ref += reference[i].T;
    mean_est += estimate[i].T;
  }
  mean_ref /= static_cast<double>(n);
  mean_est /= static_cast<double>(n);
  double sum = 0.0;
  size_t used = 0;
  for (size_t i = 0; i < n; ++i) {
    const double norm_ref = (reference[i].T - mean_ref).norm();
    if (!(norm_ref > min_norm_m)) continue;
    sum += (estimate[i].T - mean_est).norm() / norm_ref;
    ++used;
  }
  if (frames_used) *frames_used = used;
  return used ? sum / static_cast<double>(used) : kNaN;
}

bool EvaluationOptions::IsValid(std::string* why) const {
  return association.IsValid(why) && alignment.IsValid(why) && rpe.IsValid(why) &&
         core::CheckNonNegative("scale_min_norm_m", scale_min_norm_m, why);
}

std::string TrajectoryEvaluation::BriefReport() const {
  std::string out = "matched poses: " + std::to_string(matched) + "\n";
  out += ate.BriefReport() + "\n";
  out += rpe.BriefReport() + " (" + std::to_string(rpe.pairs.size()) + " pairs)\n";
  out += "scale factor rho: " + core::FormatNumber(scale_factor) + "\n";
  out += "Sim(3) scale: " + core::FormatNumber(sim3_scale) + "\n";
  return out;
}

TrajectoryEvaluation EvaluateTrajectory(const std::vector<core::StampedPose>& reference,
                                        const std::vector<core::StampedPose>& estimate,
                                        const EvaluationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw core::InvalidInput("evaluation options: " + why);
  const MatchedTrajectories matched = MatchTrajectories(reference, estimate, options.association);
  if (matched.size() == 0) {
    throw core::InvalidInput("no matching time stamps between reference and estimate within " +
                             core::FormatNumber(options.association.max_diff_s) + " s");
  }
  TrajectoryEvaluation result;
  result.matched = matched.size();
  const std::vector<Vec3> X_ref = Positions(matched.reference);
  const std::vector<Vec3> X_est = Positions(matched.estimate);
  if (!Align(X_est, X_ref, options.alignment, &result.alignment, &why)) {
    throw core::InvalidInput(std::string("alignment ") + AlignmentName(options.alignment.mode) +
                             ": " + why);
  }
  std::vector<core::Pose> aligned;
  aligned.reserve(matched.size());
  for (const core::Pose& g : matched.estimate) aligned.push_back(result.alignment.Apply(g));
  result.ate = ComputeAte(matched.reference, aligned);
  result.rpe = ComputeRpe(matched, aligned, options.rpe);
  result.scale_factor = ScaleFactor(matched.reference, matched.estimate, options.scale_min_norm_m);
  Similarity sim3;
  result.sim3_scale = UmeyamaAlignment(X_est, X_ref, true, &sim3) ? sim3.scale : kNaN;
  return result;
}

}  // namespace viomc::evaluation
