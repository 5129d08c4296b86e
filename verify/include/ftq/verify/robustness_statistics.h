// Order statistics, Spearman rank correlation and a binomial confidence interval: the numbers of a
// study report. Everything is deterministic (sorts with index tie-breaks), so the same samples give
// the same bytes whatever the number of threads or ranks that produced them.
#pragma once

#include <optional>
#include <utility>
#include <vector>

namespace ftq::robustness {

/// Distribution of one metric over a set of samples.
struct Quantiles {
  long long count = 0;  ///< samples it covers (0: every other field is 0)
  double mean = 0, min = 0, p05 = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
};

/// Quantile q ∈ [0, 1] of sorted values by linear interpolation between order statistics
/// (Hyndman–Fan type 7, numpy's default): h = (n − 1) q, x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋]).
double QuantileSorted(const std::vector<double>& sorted, double q);

Quantiles QuantilesOf(std::vector<double> values);

/// Ranks 1..n with ties given the mean of the ranks they span (the "fractional" ranking).
std::vector<double> FractionalRanks(const std::vector<double>& x);

/// Spearman's ρ: Pearson correlation of the fractional ranks (the tie-correct form; without ties it
/// equals 1 − 6 Σ d² / (n (n² − 1))). Nothing when n < 3 or either variable is constant.
std::optional<double> SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

/// Two-sided z for a 95 % interval.
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson score interval of a binomial proportion k/n (better than the normal interval near 0 and
/// 1, where success rates live): (p̂ + z²/2n ± z sqrt(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n).
std::pair<double, double> WilsonInterval(long long k, long long n, double z = kZ95);

}  // namespace ftq::robustness
