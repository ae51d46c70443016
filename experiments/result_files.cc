#include "experiments/result_files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/text_io.h"
#include "core/time.h"
#include "evaluation/chi_square.h"
#include "evaluation/statistics.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A result field: empty when not finite (core::AppendResult).
std::string Num(double v) {
  std::string s;
  core::AppendResult(&s, v);
  return s;
}

/// Distribution statistics of one metric over the finite values.
void AppendDistribution(std::string* out, std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  const evaluation::BoxPlotStats box = evaluation::ComputeBoxPlot(values);
  double sq = 0;
  for (double v : values) sq += (v - box.mean) * (v - box.mean);
  const double std = values.size() > 1 ? std::sqrt(sq / (values.size() - 1)) : kNaN;
  const double fields[8] = {box.mean,         std,
                            box.median,       box.q1,
                            box.q3,           box.whisker_low,
                            box.whisker_high, static_cast<double>(box.fliers.size())};
  *out += ',';
  core::AppendNumber(out, static_cast<long long>(values.size()));
  for (double v : fields) {
    *out += ',';
    core::AppendResult(out, v);
  }
}

/// The header of the columns SettingColumns writes.
constexpr const char* kSettingHeader =
    "setting,setting_name,sigma_px,drift_px,attribution,assumed_sigma_px";

/// The values of one metric over the rows.
std::vector<double> MetricValues(const std::vector<const TrialRow*>& rows,
                                 const MetricColumn& metric) {
  std::vector<double> v;
  for (const TrialRow* r : rows) v.push_back(metric.Value(r->metrics));
  return v;
}

std::string SummaryHeader() {
  std::string h = std::string(kSettingHeader) + ",estimator,trials,diverged";
  for (const MetricColumn& m : TrialMetricColumns()) {
    if (!m.summarized) continue;
    for (const char* s :
         {"n", "mean", "std", "median", "q1", "q3", "whisker_low", "whisker_high", "fliers"}) {
      h += std::string(",") + m.name + "_" + s;
    }
  }
  h += ",tail_k,tail_n,tail_fraction,tail_lower,tail_upper";
  h += ",cov_norm_mean_sample,cov_norm_t_mean,cov_norm_t_median,cov_norm_t_q1,cov_norm_t_q3";
  for (int r = 0; r < 9; ++r) {
    for (int c = r; c < 9; ++c) h += ",msc_" + std::to_string(r) + "_" + std::to_string(c);
  }
  h += ",anees_pose_mean,anees_pose_in_band,anees_state_mean,anees_state_in_band\n";
  return h;
}

std::string SettingColumns(const SweepSetting& s) {
  std::string line;
  core::AppendNumber(&line, static_cast<long long>(s.index));
  line += "," + s.name;
  for (double v : {s.sigma_px, s.drift_px, s.attribution, s.assumed_sigma_px}) {
    line += ',';
    core::AppendNumber(&line, v);
  }
  return line;
}

/// One summary.csv line of a setting and estimator (without the setting columns).
std::string SummaryLine(const std::vector<const TrialRow*>& rows, const ExactSums& sums,
                        SettingSummary* brief) {
  std::string line;
  int diverged = 0;
  for (const TrialRow* r : rows) diverged += r->metrics.diverged;
  line += ',';
  core::AppendNumber(&line, static_cast<long long>(rows.size()));
  line += ',';
  core::AppendNumber(&line, static_cast<long long>(diverged));
  for (const MetricColumn& m : TrialMetricColumns()) {
    if (m.summarized) AppendDistribution(&line, MetricValues(rows, m));
  }
  std::vector<double> ate;
  for (const TrialRow* r : rows) {
    if (std::isfinite(r->metrics.ate_se3_rmse)) ate.push_back(r->metrics.ate_se3_rmse);
  }
  const evaluation::BinomialProportion tail = evaluation::TailProbability(ate, 2.0);
  line += ',';
  core::AppendNumber(&line, static_cast<long long>(tail.successes));
  line += ',';
  core::AppendNumber(&line, static_cast<long long>(tail.trials));
  for (double v : {tail.fraction, tail.lower, tail.upper}) line += ',' + Num(v);

  // Sample covariance over frames t >= 1 (frame 0 is the exact start: zero error).
  const evaluation::ErrorMomentSums moments = sums.ToErrorMoments();
  evaluation::Mat9 mean = evaluation::Mat9::Zero();
  std::vector<double> norms;
  for (size_t t = 1; t < moments.frames(); ++t) {
    if (moments.count[t] < 2) continue;
    const evaluation::Mat9 cov = moments.Covariance(t);
    mean += cov;
    norms.push_back(cov.norm());
  }
  if (!norms.empty()) mean /= static_cast<double>(norms.size());
  if (norms.empty()) mean.setConstant(kNaN);
  const evaluation::BoxPlotStats norm_box = evaluation::ComputeBoxPlot(norms);
  for (double v : {mean.norm(), norm_box.mean, norm_box.median, norm_box.q1, norm_box.q3}) {
    line += ',' + Num(v);
  }
  for (int r = 0; r < 9; ++r) {
    for (int c = r; c < 9; ++c) line += ',' + Num(mean(r, c));
  }
  // Average NEES per frame and the fraction of frames inside its chi-square 95% band.
  const evaluation::NeesSums nees = sums.ToNeesSums();
  double pose_sum = 0, state_sum = 0;
  size_t used = 0, pose_in = 0, state_in = 0;
  for (size_t t = 1; t < nees.count.size(); ++t) {
    if (nees.count[t] < 1) continue;
    const evaluation::Nees avg = nees.Average(t);
    const int n = static_cast<int>(nees.count[t]);
    const auto band6 = evaluation::AverageNeesBand(6, n), band9 = evaluation::AverageNeesBand(9, n);
    pose_sum += avg.pose;
    state_sum += avg.state;
    pose_in += avg.pose >= band6.lower && avg.pose <= band6.upper;
    state_in += avg.state >= band9.lower && avg.state <= band9.upper;
    ++used;
  }
  const double u = static_cast<double>(used);
  for (double v : {used ? pose_sum / u : kNaN, used ? pose_in / u : kNaN,
                   used ? state_sum / u : kNaN, used ? state_in / u : kNaN}) {
    line += ',' + Num(v);
  }
  brief->trials = static_cast<int>(rows.size());
  brief->diverged = diverged;
  brief->ate_mean = ate.empty() ? kNaN : evaluation::ComputeBoxPlot(ate).mean;
  brief->nees_pose_mean = used ? pose_sum / u : kNaN;
  brief->cov_norm_mean_sample = mean.norm();
  brief->tail_fraction = tail.fraction;
  brief->tail_lower = tail.lower;
  brief->tail_upper = tail.upper;
  return line + "\n";
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  const double upper = v[h];
  if (v.size() % 2) return upper;
  return 0.5 * (*std::max_element(v.begin(), v.begin() + h) + upper);
}

/// `v` for a terminal line with `digits` significant digits; "-" when it is undefined (a
/// statistic of trials that all diverged), never nan.
std::string Brief(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream out;
  out.precision(digits);
  out << v;
  return out.str();
}

}  // namespace

std::string SettingSummary::BriefReport() const {
  auto text = [](double v) { return Brief(v, 4); };
  std::ostringstream out;
  out << setting_name << " " << estimator << ": " << trials << " trials, " << diverged
      << " diverged, mean ATE " << text(ate_mean) << " m, average NEES " << text(nees_pose_mean)
      << " (6), ||mean sample cov|| " << text(cov_norm_mean_sample) << ", tail "
      << text(tail_fraction) << " [" << text(tail_lower) << ", " << text(tail_upper) << "]";
  return out.str();
}

std::vector<SettingSummary> WriteResultFiles(const std::string& dir, const Manifest& manifest,
                                             bool complete) {
  std::string trials =
      std::string(kSettingHeader) + ",estimator,trial,seed" + MetricFieldsHeader() + "\n";
  std::string timings = "setting,setting_name,estimator,trial,wall_time_s,frames,ms_per_frame\n";
  std::string summary = SummaryHeader();
  std::vector<SettingSummary> briefs;
  std::error_code ec;
  fs::create_directories(dir + "/stats", ec);
  for (const SweepSetting& setting : manifest.settings) {
    SettingResults results = LoadSettingResults(dir, setting.index, manifest.estimators);
    const std::string where = SettingStatePath(dir, setting.index);
    std::vector<std::vector<const TrialRow*>> by_estimator(manifest.estimators.size());
    for (const TrialRow& r : results.rows) {
      by_estimator[EstimatorPosition(manifest.estimators, r.estimator, where)].push_back(&r);
    }
    const std::string columns = SettingColumns(setting);
    for (size_t e = 0; e < manifest.estimators.size(); ++e) {
      auto& rows = by_estimator[e];
      std::sort(rows.begin(), rows.end(),
                [](const TrialRow* a, const TrialRow* b) { return a->trial < b->trial; });
      for (const TrialRow* r : rows) {
        std::string line = columns + "," + r->estimator + ",";
        core::AppendNumber(&line, static_cast<long long>(r->trial));
        line += "," + std::to_string(manifest.seed);
        AppendMetricFields(r->metrics, &line);
        trials += line + "\n";
        const TrialMetrics& m = r->metrics;
        timings += std::to_string(setting.index) + "," + setting.name + "," + r->estimator + "," +
                   std::to_string(r->trial) + "," + Num(m.wall_time_s) + "," +
                   std::to_string(m.frames) + "," + Num(m.WallTimePerFrameMs()) + "\n";
      }
      // Per-frame sufficient statistics of this setting and estimator.
      std::string stats = "frame,timestamp_ns,count";
      for (int r = 0; r < 9; ++r) {
        for (int c = r; c < 9; ++c) stats += ",S_" + std::to_string(r) + "_" + std::to_string(c);
      }
      stats += ",nees_count,nees_pose_sum,nees_state_sum\n";
      const ExactSums& sums = results.sums[e];
      for (size_t t = 0; t < sums.frames.size(); ++t) {
        stats += std::to_string(t) + "," +
                 std::to_string(static_cast<long long>(t) * core::kFramePeriodNs) + "," +
                 FrameSumsText(sums.frames[t]) + "\n";
      }
      core::WriteFileAtomic(dir + "/stats/" + setting.name + "." + manifest.estimators[e] + ".csv",
                            stats);
      if (complete) {
        SettingSummary brief;
        brief.setting_name = setting.name;
        brief.estimator = manifest.estimators[e];
        summary += columns + "," + manifest.estimators[e] + SummaryLine(rows, sums, &brief);
        briefs.push_back(brief);
      }
    }
  }
  core::WriteFileAtomic(dir + "/trials.csv", trials);
  core::WriteFileAtomic(dir + "/timings.csv", timings);
  if (complete) core::WriteFileAtomic(dir + "/summary.csv", summary);
  return briefs;
}

std::string EstimatorTiming::BriefReport() const {
  std::ostringstream out;
  out << estimator << ": " << trials << " trials, median " << Brief(median_trial_s, 3)
      << " s per trial, " << Brief(median_frame_ms, 3) << " ms per frame";
  return out.str();
}

std::vector<EstimatorTiming> AppendTimingMedians(const std::string& dir, const Manifest& manifest) {
  const size_t n = manifest.estimators.size();
  std::vector<std::vector<double>> trial_s(n), frame_ms(n), frames(n);
  for (const SweepSetting& setting : manifest.settings) {
    const SettingResults results = LoadSettingResults(dir, setting.index, manifest.estimators);
    for (const TrialRow& r : results.rows) {
      const size_t e = static_cast<size_t>(
          std::find(manifest.estimators.begin(), manifest.estimators.end(), r.estimator) -
          manifest.estimators.begin());
      if (e == n) continue;
      trial_s[e].push_back(r.metrics.wall_time_s);
      frames[e].push_back(static_cast<double>(r.metrics.frames));
      if (r.metrics.frames > 0) frame_ms[e].push_back(r.metrics.WallTimePerFrameMs());
    }
  }
  std::vector<EstimatorTiming> timings(n);
  std::string rows;
  for (size_t e = 0; e < n; ++e) {
    EstimatorTiming& t = timings[e];
    t.estimator = manifest.estimators[e];
    t.trials = static_cast<int>(trial_s[e].size());
    t.median_trial_s = Median(trial_s[e]);
    t.median_frame_ms = Median(frame_ms[e]);
    t.median_frames = Median(frames[e]);
    rows += "all,all," + t.estimator + ",median";
    for (double v : {t.median_trial_s, t.median_frames, t.median_frame_ms}) {
      rows += ',';
      core::AppendResult(&rows, v);
    }
    rows += '\n';
  }
  const std::string path = dir + "/timings.csv";
  core::WriteFileAtomic(path, core::ReadFile(path) + rows);
  return timings;
}

}  // namespace viomc::experiments
