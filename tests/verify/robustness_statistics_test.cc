// Statistics of a report against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/random.h"
#include "ftq/verify/robustness_statistics.h"

namespace ftq::robustness {
namespace {

constexpr double kExact = 1e-12;  ///< closed forms evaluated in double: rounding only

TEST(StudyStatistics, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> x{1, 2, 3, 4, 5};
  EXPECT_DOUBLE_EQ(QuantileSorted(x, 0.5), 3.0);
  EXPECT_NEAR(QuantileSorted(x, 0.95), 4.8, kExact);  // h = 3.8
  EXPECT_DOUBLE_EQ(QuantileSorted(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(QuantileSorted(x, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(QuantileSorted({7.0}, 0.95), 7.0);
  const Quantiles q = QuantilesOf({5, 1, 4, 2, 3});  // unsorted input
  EXPECT_EQ(q.count, 5);
  EXPECT_DOUBLE_EQ(q.mean, 3.0);
  EXPECT_DOUBLE_EQ(q.min, 1.0);
  EXPECT_DOUBLE_EQ(q.max, 5.0);
  EXPECT_DOUBLE_EQ(q.p50, 3.0);
  EXPECT_NEAR(q.p05, 1.2, kExact);
  EXPECT_EQ(QuantilesOf({}).count, 0);
  EXPECT_EQ(QuantilesOf({}).max, 0.0);  // no NaN for an empty set
}

TEST(StudyStatistics, FractionalRanksAverageTies) {
  EXPECT_EQ(FractionalRanks({10, 20, 20, 30}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(FractionalRanks({3, 1, 2}), (std::vector<double>{3, 1, 2}));
  EXPECT_EQ(FractionalRanks({5, 5, 5}), (std::vector<double>{2, 2, 2}));
}

TEST(StudyStatistics, SpearmanMatchesHandComputedValues) {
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

TEST(StudyStatistics, SpearmanIsUndefinedForConstantsAndTinySets) {
  EXPECT_FALSE(SpearmanCorrelation({1, 2, 3}, {4, 4, 4}).has_value());
  EXPECT_FALSE(SpearmanCorrelation({1, 2}, {2, 1}).has_value());
  EXPECT_FALSE(SpearmanCorrelation({1, 2, 3}, {1, 2}).has_value());
}

TEST(StudyStatistics, SpearmanOfIndependentVariablesIsNearZero) {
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

TEST(StudyStatistics, WilsonIntervalMatchesTheClosedForm) {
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
}  // namespace ftq::robustness
