/// Distribution statistics of per-frame and per-trial errors, with the definitions of numpy
/// (evo's statistics) and matplotlib (the paper's box plots), so numbers agree with both.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace viomc::evaluation {

/// Summary of a set of errors e_1..e_n (NaN everywhere when n = 0):
///   rmse = sqrt(sum e_i^2 / n), mean = sum e_i / n,
///   std = sqrt(sum (e_i - mean)^2 / n)   (population std, numpy's default, as evo reports it),
///   median by linear interpolation (numpy.median), min, max.
struct ErrorStatistics {
  size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;

  /// One line, e.g. "rmse 0.012 mean 0.011 median 0.01 std 0.004 min 0 max 0.03 (n = 100)".
  std::string BriefReport() const;
};

/// The statistics of `values` (any order).
ErrorStatistics Summarize(const std::vector<double>& values);

/// The q-th percentile (q in [0, 100]) of ascending `sorted` values by numpy's default linear
/// rule: h = (n - 1) q / 100, value = x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]).
/// NaN when empty.
double PercentileOfSorted(const std::vector<double>& sorted, double q);

/// Box-plot statistics as matplotlib.cbook.boxplot_stats computes them (whis = 1.5):
///   q1, median, q3 = percentiles 25, 50, 75 (linear rule above), iqr = q3 - q1;
///   whisker_high = the largest value <= q3 + whis iqr (q3 if that is below q3),
///   whisker_low  = the smallest value >= q1 - whis iqr (q1 if that is above q1);
///   fliers = the values below whisker_low, then those above whisker_high (each in input order,
///   as matplotlib concatenates them); mean = sum / n.
struct BoxPlotStats {
  size_t count = 0;
  double mean = 0.0;
  double median = 0.0;
  double q1 = 0.0;
  double q3 = 0.0;
  double iqr = 0.0;
  double whisker_low = 0.0;
  double whisker_high = 0.0;
  std::vector<double> fliers;

  /// One line with every field but the fliers (their count instead).
  std::string BriefReport() const;
};

/// Box-plot statistics of `values`; whis is the whisker reach in IQRs (> 0). NaN fields when empty.
BoxPlotStats ComputeBoxPlot(const std::vector<double>& values, double whis = 1.5);

/// A binomial proportion k / n with its Wilson score interval:
///   center = (k + z^2/2) / (n + z^2),
///   half   = z / (n + z^2) * sqrt(k (n - k) / n + z^2 / 4),
/// z the two-sided normal quantile of the confidence. Unlike the Wald interval it stays inside
/// [0, 1] and is not degenerate at k = 0 (upper bound z^2 / (n + z^2)), which matters for tail
/// probabilities near 1 in 100.
struct BinomialProportion {
  size_t successes = 0;
  size_t trials = 0;
  double fraction = 0.0;  ///< k / n (NaN when n = 0)
  double lower = 0.0;     ///< Wilson lower bound
  double upper = 0.0;     ///< Wilson upper bound
  double confidence = 0.95;

  /// e.g. "3/100 = 0.03 [0.0103, 0.0845] (95% Wilson)".
  std::string BriefReport() const;
};

/// The Wilson interval of k successes in n trials, confidence in (0, 1).
BinomialProportion WilsonInterval(size_t successes, size_t trials, double confidence = 0.95);

/// Tail probability of per-trial ATEs: the fraction of trials with ate > factor * mean(ate)
/// (the paper's "more than 1 in 100" claim uses factor 2), with its Wilson interval.
BinomialProportion TailProbability(const std::vector<double>& ate, double factor = 2.0,
                                   double confidence = 0.95);

/// The mean difference of paired values d_i = a_i - b_i (the same trial of two estimators), over
/// the i where both are finite, with its Student-t interval:
///   mean +- t_{(1+c)/2, n-1} * s / sqrt(n),   s^2 = sum (d_i - mean)^2 / (n - 1),
/// c the confidence. Pairing removes the trial-to-trial spread that the two share, so a
/// difference far smaller than either spread can be significant. NaN interval when n < 2.
struct PairedDifference {
  size_t count = 0;   ///< pairs with both values finite
  double mean = 0.0;  ///< mean of a_i - b_i (NaN when n = 0)
  double lower = 0.0, upper = 0.0;
  double confidence = 0.95;

  /// e.g. "-0.0012 [-0.0018, -0.0006] (95% t, n = 20)".
  std::string BriefReport() const;
};

/// The paired difference of a and b (equal sizes, a_i and b_i from the same trial), confidence in
/// (0, 1). Throws std::invalid_argument when the sizes differ.
PairedDifference PairedDifferenceOf(const std::vector<double>& a, const std::vector<double>& b,
                                    double confidence = 0.95);

}  // namespace viomc::evaluation
