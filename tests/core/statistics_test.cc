// The one statistics module (ftq/statistics.h): Clopper–Pearson against known values, samples
// needed, the nearest-rank percentile every report prints, Spearman, Wilson and histograms.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/random.h"
#include "ftq/statistics.h"

namespace ftq {
namespace {

constexpr double kExact = 1e-12;  ///< closed forms evaluated in double: rounding only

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

// The unified percentile: nearest rank, ⌈p n⌉-th smallest, an observed value (never the type-7
// interpolation montecarlo used to print: p95 of 1..5 is 5, not 4.8).
TEST(Percentiles, NearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_EQ(NearestRankPercentile(v, 0.05), 5);
  EXPECT_EQ(NearestRankPercentile(v, 0.50), 50);
  EXPECT_EQ(NearestRankPercentile(v, 0.95), 95);  // p n = 95.00000000000001 must not give 96
  EXPECT_EQ(NearestRankPercentile(v, 0.99), 99);
  EXPECT_EQ(NearestRankPercentile(v, 1.0), 100);
  EXPECT_EQ(NearestRankPercentile({3.0}, 0.5), 3.0);
  EXPECT_EQ(NearestRankPercentile({1, 2, 3, 4, 5}, 0.95), 5.0);
  EXPECT_EQ(NearestRankPercentile({1, 2, 3, 4, 5}, 0.05), 1.0);
  EXPECT_EQ(NearestRankPercentile({1, 2, 3, 4, 5}, 0.5), 3.0);
  EXPECT_THROW(NearestRankPercentile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(NearestRankPercentile({1.0}, 0.0), std::invalid_argument);
}

TEST(Percentiles, DescribeIsOrderFreeAndNullWhenEmpty) {
  const Stats s = Describe({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(s.mean, 2.5);
  EXPECT_EQ(s.p05, 1.0);
  EXPECT_EQ(s.p50, 2.0);  // ⌈0.5 · 4⌉ = 2nd smallest
  EXPECT_EQ(s.p95, 4.0);
  const Stats t = Describe({2.0, 4.0, 1.0, 3.0});
  EXPECT_EQ(StatsToJson(s).dump(), StatsToJson(t).dump());
  const nlohmann::json empty = StatsToJson(Describe({}));
  EXPECT_EQ(empty["count"], 0);
  for (const char* k : {"mean", "min", "p05", "p50", "p95", "p99", "max"}) {
    EXPECT_TRUE(empty[k].is_null()) << k;  // no number where there is no data
  }
}

TEST(Statistics, FractionalRanksAverageTies) {
  EXPECT_EQ(FractionalRanks({10, 20, 20, 30}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(FractionalRanks({3, 1, 2}), (std::vector<double>{3, 1, 2}));
  EXPECT_EQ(FractionalRanks({5, 5, 5}), (std::vector<double>{2, 2, 2}));
}

TEST(Statistics, SpearmanMatchesHandComputedValues) {
  // no ties: ρ = 1 − 6 Σd² / (n(n² − 1)) = 1 − 6·4/120 = 0.8
  EXPECT_NEAR(*SpearmanCorrelation({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8, kExact);
  // ties: ranks x = (1, 2.5, 2.5, 4), y = (1, 3, 2, 4) → 4.5 / sqrt(4.5 · 5)
  EXPECT_NEAR(*SpearmanCorrelation({1, 2, 2, 3}, {1, 3, 2, 4}), 4.5 / std::sqrt(22.5), kExact);
  // invariant under monotone maps, sign follows the direction
  std::vector<double> x, cube, neg_exp;
  for (int i = 0; i < 50; ++i) {
    const double v = std::sin(1.3 * i);  // distinct, unordered
    x.push_back(v);
    cube.push_back(v * v * v);
    neg_exp.push_back(-std::exp(v));
  }
  EXPECT_NEAR(*SpearmanCorrelation(x, cube), 1.0, kExact);
  EXPECT_NEAR(*SpearmanCorrelation(x, neg_exp), -1.0, kExact);
}

TEST(Statistics, SpearmanIsUndefinedForConstantsAndTinySets) {
  EXPECT_FALSE(SpearmanCorrelation({1, 2, 3}, {4, 4, 4}).has_value());
  EXPECT_FALSE(SpearmanCorrelation({1, 2}, {2, 1}).has_value());
  EXPECT_FALSE(SpearmanCorrelation({1, 2, 3}, {1, 2}).has_value());
}

TEST(Statistics, SpearmanOfIndependentVariablesIsNearZero) {
  Rng rng(5, 0);
  std::vector<double> a, b;
  for (int i = 0; i < 4000; ++i) {
    a.push_back(rng.Uniform());
    b.push_back(rng.Normal());
  }
  // under independence ρ ≈ N(0, 1/(n − 1)): 1/sqrt(3999) = 0.0158; allow 4 of those
  EXPECT_LT(std::fabs(*SpearmanCorrelation(a, b)), 4 * 0.0158);
  // and a binary indicator of a correlated event is detected
  std::vector<double> fail;
  for (double v : a) fail.push_back(v > 0.9 ? 1.0 : 0.0);
  EXPECT_GT(*SpearmanCorrelation(a, fail), 0.5);
}

TEST(Statistics, WilsonIntervalMatchesTheClosedForm) {
  const auto [lo, hi] = WilsonInterval(50, 100);
  EXPECT_NEAR(lo, 0.40383, 1e-5);  // textbook value for 50/100 at 95 %
  EXPECT_NEAR(hi, 0.59617, 1e-5);
  const auto [lo0, hi0] = WilsonInterval(0, 10);
  EXPECT_EQ(lo0, 0.0);
  const double z2 = kZ95 * kZ95;
  EXPECT_NEAR(hi0, (z2 / 10) / (1 + z2 / 10), kExact);  // k = 0: z²/n / (1 + z²/n)
  const auto [lo1, hi1] = WilsonInterval(10, 10);
  EXPECT_NEAR(lo1, 1.0 - hi0, kExact);
  EXPECT_NEAR(hi1, 1.0, kExact);
}

}  // namespace
}  // namespace ftq
