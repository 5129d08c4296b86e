#include "ftq/statistics.h"

#include <boost/math/special_functions/beta.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ftq {
namespace {

void RequireConfidence(double c) {
  if (!(c > 0.0 && c < 1.0)) {
    throw std::invalid_argument("confidence = " + std::to_string(c) + " violates 0 < confidence < 1");
  }
}

void RequireCount(long long k, long long n) {
  if (k < 0 || k > n) {
    throw std::invalid_argument("violations = " + std::to_string(k) + " is not in [0, samples = " +
                                std::to_string(n) + "]");
  }
}

}  // namespace

double NearestRankPercentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("NearestRankPercentile of no values");
  if (!(p > 0.0 && p <= 1.0)) throw std::invalid_argument("percentile p must be in (0, 1]");
  const double n = static_cast<double>(sorted.size());
  // ⌈p n⌉ with a guard against p n = 95.00000000000001 for p = 0.95, n = 100.
  long long rank = static_cast<long long>(std::ceil(p * n - 1e-9));
  rank = std::clamp<long long>(rank, 1, static_cast<long long>(sorted.size()));
  return sorted[rank - 1];
}

Stats Describe(std::vector<double> v) {
  Stats s;
  s.count = static_cast<long long>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  // summed in sorted order: the mean does not depend on the order the samples arrived in
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.min = v.front();
  s.max = v.back();
  s.p05 = NearestRankPercentile(v, 0.05);
  s.p50 = NearestRankPercentile(v, 0.50);
  s.p95 = NearestRankPercentile(v, 0.95);
  s.p99 = NearestRankPercentile(v, 0.99);
  return s;
}

nlohmann::json StatsToJson(const Stats& s) {
  auto v = [&](double x) { return s.count > 0 ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"count", s.count}, {"mean", v(s.mean)}, {"min", v(s.min)}, {"p05", v(s.p05)},
          {"p50", v(s.p50)},   {"p95", v(s.p95)},   {"p99", v(s.p99)}, {"max", v(s.max)}};
}

double ClopperPearsonUpper(long long k, long long n, double c) {
  RequireConfidence(c);
  RequireCount(k, n);
  if (n == 0 || k == n) return 1.0;
  if (k == 0) return -std::expm1(std::log1p(-c) / static_cast<double>(n));  // 1 − (1 − c)^(1/n)
  return boost::math::ibeta_inv(static_cast<double>(k + 1), static_cast<double>(n - k), c);
}

double ClopperPearsonLower(long long k, long long n, double c) {
  RequireCount(k, n);
  if (n == 0 || k == 0) return 0.0;
  return 1.0 - ClopperPearsonUpper(n - k, n, c);  // the bound on the complementary event
}

long long SamplesForZeroViolations(double eps, double c) {
  if (!(eps > 0.0 && eps < 1.0)) {
    throw std::invalid_argument("epsilon = " + std::to_string(eps) + " violates 0 < epsilon < 1");
  }
  RequireConfidence(c);
  // A relative guard keeps ln(0.05)/ln(0.99) = 298.07.. from rounding across an integer.
  const double n = std::ceil(std::log1p(-c) / std::log1p(-eps) * (1.0 - 1e-12));
  if (!(n < 0x1.0p62)) {
    throw std::overflow_error("samples needed for epsilon = " + std::to_string(eps) +
                              " exceed 2^62");
  }
  return static_cast<long long>(n);
}

std::pair<double, double> WilsonInterval(long long k, long long n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z2 = z * z;
  const double centre = p + z2 / (2 * nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  const double denom = 1 + z2 / nn;
  return {std::max(0.0, (centre - half) / denom), std::min(1.0, (centre + half) / denom)};
}

std::vector<double> FractionalRanks(const std::vector<double>& x) {
  const size_t n = x.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> rank(n);
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && x[order[j]] == x[order[i]]) ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + 1 + j);  // ranks i+1 .. j
    for (size_t k = i; k < j; ++k) rank[order[k]] = mean_rank;
    i = j;
  }
  return rank;
}

std::optional<double> SpearmanCorrelation(const std::vector<double>& x,
                                          const std::vector<double>& y) {
  const size_t n = x.size();
  if (n != y.size() || n < 3) return std::nullopt;
  const std::vector<double> rx = FractionalRanks(x), ry = FractionalRanks(y);
  const double mean = 0.5 * static_cast<double>(n + 1);  // of ranks 1..n, ties included
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dx = rx[i] - mean, dy = ry[i] - mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx <= 0.0 || syy <= 0.0) return std::nullopt;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

}  // namespace ftq
