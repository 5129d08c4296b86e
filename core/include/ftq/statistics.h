// The statistics of every report (verify, montecarlo, tune): one percentile definition, one
// distribution summary, binomial bounds and rank correlation.
//
// Percentiles are nearest-rank: the p-th percentile of n values is the ⌈p n⌉-th smallest (1-based),
// an observed value, never an interpolation (Hyndman–Fan type 1). Every report that prints a
// percentile says so (docs/verify-reference.md, docs/montecarlo-reference.md).
//
// Clopper–Pearson, one-sided: with k violations in n independent samples, the upper bound p_u at
// confidence c is the p for which observing k or fewer violations has probability 1 − c:
//   Σ_{i ≤ k} C(n, i) p_u^i (1 − p_u)^(n−i) = 1 − c   ⇔   p_u = I⁻¹_c(k + 1, n − k)
// (I⁻¹ the inverse regularised incomplete beta function); p_u = 1 for k = n, and for k = 0 it is
// the closed form 1 − (1 − c)^(1/n) (the "rule of three": ≈ 3/n at c = 0.95).
// Samples needed so that zero violations certify p ≤ ε at confidence c: n = ⌈ln(1 − c)/ln(1 − ε)⌉.
//
// Everything is deterministic (sorts with index tie-breaks, sums in sorted order), so the same
// values give the same bytes whatever the order, threads or ranks that produced them.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <utility>
#include <vector>

namespace ftq {

/// Nearest-rank percentile of `sorted` (ascending, non-empty), 0 < p ≤ 1.
double NearestRankPercentile(const std::vector<double>& sorted, double p);

/// Distribution of one quantity over a set of samples.
struct Stats {
  long long count = 0;  ///< values it covers; the others are meaningful when count > 0
  double mean = 0, min = 0, p05 = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
};
/// count, mean (summed in ascending order), min, nearest-rank p05, p50, p95, p99, max.
Stats Describe(std::vector<double> values);
/// {"count", "mean", "min", "p05", "p50", "p95", "p99", "max"}; null statistics when count = 0.
nlohmann::json StatsToJson(const Stats& s);

/// One-sided upper bound on a probability from k events in n trials. Requires 0 ≤ k ≤ n,
/// 0 < c < 1; n = 0 gives 1.
double ClopperPearsonUpper(long long k, long long n, double confidence);
/// One-sided lower bound p_l: P(X ≥ k | p_l) = 1 − c, i.e. p_l = 1 − ClopperPearsonUpper(n − k, n, c);
/// 0 for k = 0.
double ClopperPearsonLower(long long k, long long n, double confidence);
/// ⌈ln(1 − c)/ln(1 − ε)⌉ for 0 < ε < 1, 0 < c < 1 (throws std::invalid_argument otherwise, and
/// std::overflow_error when the count does not fit a long long).
long long SamplesForZeroViolations(double epsilon, double confidence);

/// Two-sided z for a 95 % interval.
inline constexpr double kZ95 = 1.959963984540054;
/// Wilson score interval of a binomial proportion k/n (better than the normal interval near 0 and
/// 1): (p̂ + z²/2n ± z sqrt(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n); [0, 1] for n = 0.
std::pair<double, double> WilsonInterval(long long k, long long n, double z = kZ95);

/// Ranks 1..n with ties given the mean of the ranks they span (the "fractional" ranking).
std::vector<double> FractionalRanks(const std::vector<double>& x);
/// Spearman's ρ: Pearson correlation of the fractional ranks (the tie-correct form; without ties it
/// equals 1 − 6 Σ d² / (n (n² − 1))). Nothing when n < 3 or either variable is constant.
std::optional<double> SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace ftq
