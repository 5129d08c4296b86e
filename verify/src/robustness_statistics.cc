#include "ftq/verify/robustness_statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ftq::robustness {

double QuantileSorted(const std::vector<double>& x, double q) {
  if (x.empty()) return 0.0;
  const double h = static_cast<double>(x.size() - 1) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (h - static_cast<double>(lo)) * (x[lo + 1] - x[lo]);
}

Quantiles QuantilesOf(std::vector<double> values) {
  Quantiles s;
  s.count = static_cast<long long>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  // sum in sorted order: the mean does not depend on the order the samples arrived in
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  s.min = values.front();
  s.max = values.back();
  s.p05 = QuantileSorted(values, 0.05);
  s.p50 = QuantileSorted(values, 0.50);
  s.p95 = QuantileSorted(values, 0.95);
  s.p99 = QuantileSorted(values, 0.99);
  return s;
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

}  // namespace ftq::robustness
