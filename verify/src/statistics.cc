#include "ftq/verify/statistics.h"

#include <boost/math/special_functions/beta.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ftq::verify {

double ClopperPearsonUpper(long long k, long long n, double c) {
  if (!(c > 0.0 && c < 1.0)) {
    throw std::invalid_argument("confidence = " + std::to_string(c) + " violates 0 < confidence < 1");
  }
  if (k < 0 || k > n) {
    throw std::invalid_argument("violations = " + std::to_string(k) + " is not in [0, samples = " +
                                std::to_string(n) + "]");
  }
  if (n == 0 || k == n) return 1.0;
  if (k == 0) return -std::expm1(std::log1p(-c) / static_cast<double>(n));  // 1 − (1 − c)^(1/n)
  return boost::math::ibeta_inv(static_cast<double>(k + 1), static_cast<double>(n - k), c);
}

double ClopperPearsonLower(long long k, long long n, double c) {
  if (k < 0 || k > n) {
    throw std::invalid_argument("violations = " + std::to_string(k) + " is not in [0, samples = " +
                                std::to_string(n) + "]");
  }
  if (n == 0 || k == 0) return 0.0;
  return 1.0 - ClopperPearsonUpper(n - k, n, c);  // the bound on the complementary event
}

long long SamplesForZeroViolations(double eps, double c) {
  if (!(eps > 0.0 && eps < 1.0)) {
    throw std::invalid_argument("epsilon = " + std::to_string(eps) + " violates 0 < epsilon < 1");
  }
  if (!(c > 0.0 && c < 1.0)) {
    throw std::invalid_argument("confidence = " + std::to_string(c) + " violates 0 < confidence < 1");
  }
  // A relative guard keeps ln(0.05)/ln(0.99) = 298.07.. from rounding across an integer.
  const double n = std::log1p(-c) / std::log1p(-eps);
  return static_cast<long long>(std::ceil(n * (1.0 - 1e-12)));
}

double NearestRankPercentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("NearestRankPercentile of no values");
  if (!(p > 0.0 && p <= 1.0)) throw std::invalid_argument("percentile p must be in (0, 1]");
  const double n = static_cast<double>(sorted.size());
  // ⌈p n⌉ with a guard against p n = 95.00000000000001 for p = 0.95, n = 100.
  long long rank = static_cast<long long>(std::ceil(p * n - 1e-9));
  rank = std::clamp<long long>(rank, 1, static_cast<long long>(sorted.size()));
  return sorted[rank - 1];
}

TimeStats SummarizeTimes(std::vector<double> v) {
  TimeStats s;
  s.count = static_cast<long long>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.max = v.back();
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.p50 = NearestRankPercentile(v, 0.50);
  s.p95 = NearestRankPercentile(v, 0.95);
  s.p99 = NearestRankPercentile(v, 0.99);
  return s;
}

nlohmann::json TimeStatsToJson(const TimeStats& s) {
  auto v = [&](double x) { return s.count > 0 ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"count", s.count}, {"max", v(s.max)}, {"mean", v(s.mean)},
          {"p50", v(s.p50)},   {"p95", v(s.p95)}, {"p99", v(s.p99)}};
}

}  // namespace ftq::verify
