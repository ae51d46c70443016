#include "evaluation/statistics.h"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/validation.h"
#include "evaluation/chi_square.h"

namespace viomc::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Field(const char* name, double value) {
  return std::string(name) + " " + core::FormatNumber(value);
}

}  // namespace

std::string ErrorStatistics::BriefReport() const {
  return Field("rmse", rmse) + " " + Field("mean", mean) + " " + Field("median", median) + " " +
         Field("std", std) + " " + Field("min", min) + " " + Field("max", max) +
         " (n = " + std::to_string(count) + ")";
}

double PercentileOfSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * q / 100.0;
  const double floor_h = std::floor(h);
  const size_t lo = static_cast<size_t>(floor_h);
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - floor_h) * (sorted[lo + 1] - sorted[lo]);
}

ErrorStatistics Summarize(const std::vector<double>& values) {
  ErrorStatistics s;
  s.count = values.size();
  if (values.empty()) {
    s.rmse = s.mean = s.median = s.std = s.min = s.max = kNaN;
    return s;
  }
  const double n = static_cast<double>(values.size());
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double centered = 0.0;
  for (double v : values) centered += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(centered / n);
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  s.median = PercentileOfSorted(sorted, 50.0);
  return s;
}

std::string BoxPlotStats::BriefReport() const {
  return Field("mean", mean) + " " + Field("median", median) + " " + Field("q1", q1) + " " +
         Field("q3", q3) + " " + Field("whiskers", whisker_low) + ".." +
         core::FormatNumber(whisker_high) + " fliers " + std::to_string(fliers.size()) +
         " (n = " + std::to_string(count) + ")";
}

BoxPlotStats ComputeBoxPlot(const std::vector<double>& values, double whis) {
  BoxPlotStats b;
  b.count = values.size();
  if (values.empty()) {
    b.mean = b.median = b.q1 = b.q3 = b.iqr = b.whisker_low = b.whisker_high = kNaN;
    return b;
  }
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  b.mean = sum / static_cast<double>(values.size());
  b.q1 = PercentileOfSorted(sorted, 25.0);
  b.median = PercentileOfSorted(sorted, 50.0);
  b.q3 = PercentileOfSorted(sorted, 75.0);
  b.iqr = b.q3 - b.q1;
  const double reach_high = b.q3 + whis * b.iqr;
  const double reach_low = b.q1 - whis * b.iqr;
  // The largest value within reach above, the smallest within reach below (sorted is ascending).
  const auto high = std::upper_bound(sorted.begin(), sorted.end(), reach_high);
  b.whisker_high = (high == sorted.begin() || *(high - 1) < b.q3) ? b.q3 : *(high - 1);
  const auto low = std::lower_bound(sorted.begin(), sorted.end(), reach_low);
  b.whisker_low = (low == sorted.end() || *low > b.q1) ? b.q1 : *low;
  for (double v : values) {
    if (v < b.whisker_low) b.fliers.push_back(v);
  }
  for (double v : values) {
    if (v > b.whisker_high) b.fliers.push_back(v);
  }
  return b;
}

std::string BinomialProportion::BriefReport() const {
  return std::to_string(successes) + "/" + std::to_string(trials) + " = " +
         core::FormatNumber(fraction) + " [" + core::FormatNumber(lower) + ", " +
         core::FormatNumber(upper) + "] (" + core::FormatNumber(100.0 * confidence) + "% Wilson)";
}

BinomialProportion WilsonInterval(size_t successes, size_t trials, double confidence) {
  BinomialProportion p;
  p.successes = successes;
  p.trials = trials;
  p.confidence = confidence;
  if (trials == 0 || successes > trials) {
    p.fraction = p.lower = p.upper = kNaN;
    return p;
  }
  const double k = static_cast<double>(successes), n = static_cast<double>(trials);
  const double z = TwoSidedNormalQuantile(confidence);
  const double z2 = z * z;
  const double center = (k + 0.5 * z2) / (n + z2);
  const double half = z / (n + z2) * std::sqrt(k * (n - k) / n + 0.25 * z2);
  p.fraction = k / n;
  // The score equation's roots at k = 0 and k = n are exactly 0 and 1; computed, they would be
  // off by a rounding (with fused multiply-adds, 3e-18), so they are set.
  p.lower = successes == 0 ? 0.0 : std::max(0.0, center - half);
  p.upper = successes == trials ? 1.0 : std::min(1.0, center + half);
  return p;
}

BinomialProportion TailProbability(const std::vector<double>& ate, double factor,
                                   double confidence) {
  double sum = 0.0;
  for (double v : ate) sum += v;
  const double threshold = factor * sum / static_cast<double>(std::max<size_t>(ate.size(), 1));
  size_t above = 0;
  for (double v : ate) above += v > threshold ? 1 : 0;
  return WilsonInterval(above, ate.size(), confidence);
}

std::string PairedDifference::BriefReport() const {
  return core::FormatNumber(mean) + " [" + core::FormatNumber(lower) + ", " +
         core::FormatNumber(upper) + "] (" + core::FormatNumber(100 * confidence) +
         "% t, n = " + std::to_string(count) + ")";
}

PairedDifference PairedDifferenceOf(const std::vector<double>& a, const std::vector<double>& b,
                                    double confidence) {
  if (a.size() != b.size()) throw std::invalid_argument("PairedDifferenceOf: sizes differ");
  std::vector<double> d;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) d.push_back(a[i] - b[i]);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PairedDifference out;
  out.count = d.size();
  out.confidence = confidence;
  out.mean = out.lower = out.upper = nan;
  if (d.empty()) return out;
  double sum = 0.0;
  for (double v : d) sum += v;
  out.mean = sum / d.size();
  if (d.size() < 2) return out;
  double squares = 0.0;
  for (double v : d) squares += (v - out.mean) * (v - out.mean);
  const double n = static_cast<double>(d.size());
  const boost::math::students_t t(n - 1);
  const double half =
      boost::math::quantile(t, 0.5 + 0.5 * confidence) * std::sqrt(squares / (n - 1) / n);
  out.lower = out.mean - half;
  out.upper = out.mean + half;
  return out;
}

}  // namespace viomc::evaluation
