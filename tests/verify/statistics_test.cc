// Clopper–Pearson against known values, samples needed, percentiles.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/verify/statistics.h"

namespace ftq::verify {
namespace {

// Reference values: bisection (200 halvings at 30 digits) on the binomial tail
// Σ_{i≤k} C(n,i) p^i (1−p)^(n−i) = 1 − c, an independent route to the same bound; boost's
// incomplete-beta inverse agrees to ~1e-15 relative, 1e-12 leaves room for its iteration.
constexpr double kRel = 1e-12;

struct Known {
  long long k, n;
  double c, upper;
};

TEST(ClopperPearson, KnownValues) {
  const Known cases[] = {
      {0, 10, 0.95, 0.258865550893052},      // 1 − 0.05^(1/10)
      {1, 10, 0.95, 0.394163302436505},
      {5, 10, 0.95, 0.777558898991871},
      {3, 100, 0.99, 0.0969710452653445},
      {0, 3000, 0.95, 0.000998079011996587},  // the rule of three: ≈ 3/3000
      {10, 10000, 0.95, 0.00169563145364538},
  };
  for (const Known& c : cases) {
    EXPECT_NEAR(ClopperPearsonUpper(c.k, c.n, c.c), c.upper, kRel * c.upper) << c.k << "/" << c.n;
  }
}

// Property: at the bound, the probability of k or fewer violations is exactly 1 − c.
TEST(ClopperPearson, TailAtTheBoundIsOneMinusConfidence) {
  for (long long n : {7LL, 50LL, 400LL}) {
    for (long long k = 1; k < n; k += n / 5 + 1) {
      const double p = ClopperPearsonUpper(k, n, 0.9);
      double tail = 0.0;
      for (long long i = 0; i <= k; ++i) {
        tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                         i * std::log(p) + (n - i) * std::log1p(-p));
      }
      EXPECT_NEAR(tail, 0.1, 1e-9) << k << "/" << n;
    }
  }
}

TEST(ClopperPearson, EdgesAndErrors) {
  EXPECT_EQ(ClopperPearsonUpper(0, 0, 0.95), 1.0);  // no conclusive sample: nothing is known
  EXPECT_EQ(ClopperPearsonUpper(4, 4, 0.95), 1.0);
  EXPECT_THROW(ClopperPearsonUpper(5, 4, 0.95), std::invalid_argument);
  EXPECT_THROW(ClopperPearsonUpper(-1, 4, 0.95), std::invalid_argument);
  EXPECT_THROW(ClopperPearsonUpper(0, 4, 1.0), std::invalid_argument);
  // More samples without a violation give a tighter bound.
  EXPECT_LT(ClopperPearsonUpper(0, 1000, 0.95), ClopperPearsonUpper(0, 100, 0.95));
}

TEST(ClopperPearson, LowerBound) {
  // k = n: P(X = n | p) = p^n = 1 − c → p_l = (1 − c)^(1/n); 0.05^(1/210) = 0.985836..
  EXPECT_NEAR(ClopperPearsonLower(210, 210, 0.95), std::pow(0.05, 1.0 / 210), 1e-12);
  EXPECT_EQ(ClopperPearsonLower(0, 50, 0.95), 0.0);
  // 9 of 10: the complement of 1 of 10, 1 − 0.394163302436505.
  EXPECT_NEAR(ClopperPearsonLower(9, 10, 0.95), 1.0 - 0.394163302436505, 1e-12);
  EXPECT_LT(ClopperPearsonLower(5, 10, 0.95), 0.5);
  EXPECT_GT(ClopperPearsonUpper(5, 10, 0.95), 0.5);
}

TEST(SamplesNeeded, ZeroViolationFormula) {
  // ln(0.05)/ln(0.99) = 298.07 → 299;  ln(0.01)/ln(0.999) = 4602.87 → 4603.
  EXPECT_EQ(SamplesForZeroViolations(0.01, 0.95), 299);
  EXPECT_EQ(SamplesForZeroViolations(0.001, 0.99), 4603);
  // And that many zero-violation samples do certify ε.
  EXPECT_LE(ClopperPearsonUpper(0, 299, 0.95), 0.01);
  EXPECT_GT(ClopperPearsonUpper(0, 298, 0.95), 0.01);
  EXPECT_THROW(SamplesForZeroViolations(0.0, 0.95), std::invalid_argument);
}

TEST(Percentiles, NearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_EQ(NearestRankPercentile(v, 0.50), 50);
  EXPECT_EQ(NearestRankPercentile(v, 0.95), 95);
  EXPECT_EQ(NearestRankPercentile(v, 0.99), 99);
  EXPECT_EQ(NearestRankPercentile(v, 1.0), 100);
  EXPECT_EQ(NearestRankPercentile({3.0}, 0.5), 3.0);
  const TimeStats s = SummarizeTimes({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(s.mean, 2.5);
  EXPECT_EQ(s.p50, 2.0);  // ⌈0.5 · 4⌉ = 2nd smallest
  EXPECT_EQ(s.p95, 4.0);
  const nlohmann::json empty = TimeStatsToJson(SummarizeTimes({}));
  EXPECT_EQ(empty["count"], 0);
  EXPECT_TRUE(empty["max"].is_null());  // no number where there is no data
}

}  // namespace
}  // namespace ftq::verify
