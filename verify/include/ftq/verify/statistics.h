// Statistics of a Monte-Carlo verification (issue 5, item 4).
//
// Clopper–Pearson, one-sided: with k violations in n independent samples, the upper bound p_u at
// confidence c is the p for which observing k or fewer violations has probability 1 − c:
//   Σ_{i ≤ k} C(n, i) p_u^i (1 − p_u)^(n−i) = 1 − c   ⇔   p_u = I⁻¹_c(k + 1, n − k)
// (I⁻¹ the inverse regularised incomplete beta function); p_u = 1 for k = n, and for k = 0 it is
// the closed form 1 − (1 − c)^(1/n) (the "rule of three": ≈ 3/n at c = 0.95).
// Samples needed so that zero violations certify p ≤ ε at confidence c: n = ⌈ln(1 − c)/ln(1 − ε)⌉.
// Percentiles are nearest-rank: p-th percentile = the ⌈p n⌉-th smallest value (1-based), an observed
// value, never an interpolation.
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

namespace ftq::verify {

/// One-sided upper bound on the violation probability. Requires 0 ≤ k ≤ n, 0 < c < 1; n = 0 gives 1.
double ClopperPearsonUpper(long long violations, long long samples, double confidence);
/// One-sided lower bound p_l: P(X ≥ k | p_l) = 1 − c, i.e. p_l = 1 − ClopperPearsonUpper(n − k, n, c);
/// 0 for k = 0. Says how often violations happen at least, when they do.
double ClopperPearsonLower(long long violations, long long samples, double confidence);
/// ⌈ln(1 − c)/ln(1 − ε)⌉ for 0 < ε < 1, 0 < c < 1.
long long SamplesForZeroViolations(double epsilon, double confidence);
/// Nearest-rank percentile of `sorted` (ascending, non-empty), 0 < p ≤ 1.
double NearestRankPercentile(const std::vector<double>& sorted, double p);

struct TimeStats {
  long long count = 0;  ///< number of values; the others are meaningful when count > 0
  double max = 0, mean = 0, p50 = 0, p95 = 0, p99 = 0;
};
TimeStats SummarizeTimes(std::vector<double> values);
/// {"count", "max", "mean", "p50", "p95", "p99"}; the statistics are null when count = 0.
nlohmann::json TimeStatsToJson(const TimeStats& s);

}  // namespace ftq::verify
