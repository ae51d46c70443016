#include "experiments/trial_metrics.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr bool kSummarized = true;

MetricColumn Real(const char* name, const char* unit, const char* brief, MetricGroup group,
                  bool summarized, double TrialMetrics::*field) {
  return {name, unit, brief, group, summarized, field, nullptr};
}

MetricColumn Integer(const char* name, const char* brief, MetricGroup group,
                     long long TrialMetrics::*field) {
  return {name, "", brief, group, !kSummarized, nullptr, field};
}

/// The reason as one CSV field: no separators or line breaks.
std::string CsvSafe(std::string text) {
  for (char& c : text) {
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ';';
  }
  return text;
}

}  // namespace

std::string DivergenceText(Divergence kind, const std::string& detail) {
  switch (kind) {
    case Divergence::kNone:
      return "";
    case Divergence::kNonFiniteState:
      return "non-finite state";
    case Divergence::kNonFiniteCovariance:
      return "non-finite covariance";
    case Divergence::kCovarianceNotPositiveDefinite:
      return "covariance not positive definite";
    case Divergence::kPositionError:
      return "position error " + detail;
    case Divergence::kException:
      return "exception: " + detail;
  }
  return "";
}

const std::vector<MetricColumn>& TrialMetricColumns() {
  using G = MetricGroup;
  using M = TrialMetrics;
  static const std::vector<MetricColumn> columns = {
      Real("ate_se3_rmse", "m", "ATE RMSE, SE(3)-aligned", G::kAccuracy, kSummarized,
           &M::ate_se3_rmse),
      Real("ate_posyaw_rmse", "m", "ATE RMSE, position and yaw aligned", G::kAccuracy, kSummarized,
           &M::ate_posyaw_rmse),
      Real("ate_none_rmse", "m", "ATE RMSE, not aligned", G::kAccuracy, !kSummarized,
           &M::ate_none_rmse),
      Real("rpe_trans_rmse", "m", "RPE translation RMSE, 1 s pairs", G::kAccuracy, kSummarized,
           &M::rpe_trans_rmse),
      Real("rpe_rot_rmse_deg", "deg", "RPE rotation RMSE, 1 s pairs", G::kAccuracy, kSummarized,
           &M::rpe_rot_rmse_deg),
      Real("scale_factor", "", "scale factor rho of the estimated path", G::kAccuracy, kSummarized,
           &M::scale_factor),
      Real("nees_pose_mean", "", "mean pose NEES over frames (6 dof)", G::kAccuracy, kSummarized,
           &M::nees_pose_mean),
      Real("nees_state_mean", "", "mean state NEES over frames (9 dof)", G::kAccuracy, kSummarized,
           &M::nees_state_mean),
      Real("nees_pose_in_band", "", "fraction of frames with pose NEES in its 95% band",
           G::kAccuracy, !kSummarized, &M::nees_pose_in_band),
      Real("final_position_error_m", "m", "position error at the last frame", G::kAccuracy,
           kSummarized, &M::final_position_error_m),
      Integer("frames", "frames processed", G::kRun, &M::frames),
      Real("features_in_state_mean", "", "mean features in the state per frame", G::kEstimator,
           kSummarized, &M::features_in_state_mean),
      Integer("gating_rejections", "measurements rejected by the gate", G::kEstimator,
              &M::gating_rejections),
      Real("nees_roll_pitch_mean", "", "mean roll/pitch NEES over frames (2 dof)", G::kAccuracy,
           kSummarized, &M::nees_roll_pitch_mean),
      Real("nees_yaw_mean", "", "mean yaw NEES over frames (1 dof)", G::kAccuracy, kSummarized,
           &M::nees_yaw_mean),
      Real("nees_position_mean", "", "mean position NEES over frames (3 dof)", G::kAccuracy,
           kSummarized, &M::nees_position_mean),
      Real("nees_velocity_mean", "", "mean velocity NEES over frames (3 dof)", G::kAccuracy,
           kSummarized, &M::nees_velocity_mean),
  };
  return columns;
}

double MetricColumn::Value(const TrialMetrics& m) const {
  return IsInteger() ? static_cast<double>(m.*integer) : m.*real;
}

void MetricColumn::AppendText(const TrialMetrics& m, std::string* out) const {
  if (IsInteger()) {
    core::AppendNumber(out, m.*integer);
  } else {
    core::AppendResult(out, m.*real);
  }
}

void MetricColumn::ParseText(std::string_view text, const std::string& where,
                             TrialMetrics* m) const {
  if (IsInteger()) {
    m->*integer = core::ParseInteger(text, where, name);
  } else {
    m->*real = ParseMetricNumber(text, where);
  }
}

TrialMetrics TrialMetrics::Failed(const std::string& why) {
  TrialMetrics m;
  for (const MetricColumn& c : TrialMetricColumns()) {
    if (!c.IsInteger()) m.*c.real = kNaN;
  }
  m.diverged = true;
  m.diverged_reason = DivergenceText(Divergence::kException, why);
  return m;
}

double TrialMetrics::WallTimePerFrameMs() const {
  return frames ? 1e3 * wall_time_s / frames : kNaN;
}

std::string TrialMetrics::ToJson() const {
  nlohmann::ordered_json j;
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  auto add_group = [&](MetricGroup group) {
    for (const MetricColumn& c : TrialMetricColumns()) {
      if (c.group != group) continue;
      j[c.name] = c.IsInteger() ? nlohmann::json(this->*c.integer) : number(this->*c.real);
    }
  };
  add_group(MetricGroup::kAccuracy);
  j["diverged"] = diverged;
  j["diverged_reason"] = diverged_reason;
  add_group(MetricGroup::kEstimator);
  add_group(MetricGroup::kRun);
  j["wall_time_s"] = number(wall_time_s);
  j["wall_time_per_frame_ms"] = number(WallTimePerFrameMs());
  return j.dump(2) + "\n";
}

std::string TrialMetrics::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  for (const MetricColumn& c : TrialMetricColumns()) {
    const double v = c.Value(*this);
    out << c.brief << ": ";
    if (std::isfinite(v)) {
      out << v << (*c.unit ? " " : "") << c.unit << "\n";
    } else {
      out << "-\n";  // undefined (too few frames, or diverged)
    }
  }
  out << "wall time " << wall_time_s << " s (" << WallTimePerFrameMs() << " ms per frame)"
      << (diverged ? ", DIVERGED: " + diverged_reason : std::string()) << "\n";
  return out.str();
}

void AppendMetricFields(const TrialMetrics& m, std::string* out) {
  for (const MetricColumn& c : TrialMetricColumns()) {
    *out += ',';
    c.AppendText(m, out);
  }
  *out += m.diverged ? ",1," : ",0,";
  *out += CsvSafe(m.diverged_reason);
}

std::string MetricFieldsHeader() {
  std::string h;
  for (const MetricColumn& c : TrialMetricColumns()) h += std::string(",") + c.name;
  return h + ",diverged,diverged_reason";
}

size_t MetricFieldCount() { return TrialMetricColumns().size() + 2; }

void ParseMetricFields(const std::vector<std::string_view>& fields, size_t first,
                       const std::string& where, TrialMetrics* m) {
  if (fields.size() < first + MetricFieldCount()) {
    throw core::InvalidInput(where + ": a row needs " + std::to_string(first + MetricFieldCount()) +
                             " fields");
  }
  size_t i = first;
  for (const MetricColumn& c : TrialMetricColumns()) c.ParseText(fields[i++], where, m);
  m->diverged = fields[i++] == "1";
  m->diverged_reason = std::string(fields[i]);
}

double ParseMetricNumber(std::string_view text, const std::string& where) {
  if (text.empty()) return kNaN;  // an undefined result (core::AppendResult)
  double v = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (!text.empty() && text[0] == '-' && text.size() > 1 && text[1] == 'n') ++begin;  // "-nan"
  const auto r = std::from_chars(begin, end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end) {
    throw core::InvalidInput(where + ": '" + core::Excerpt(text) + "' is not a number");
  }
  return v;
}

}  // namespace viomc::experiments
