// The counter-based generator of the noise processes (ftq/counter_rng.h): purity, agreement of the
// vector and scalar paths bit for bit, agreement with ftq::Rng, and statistical sanity with named
// tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "ftq/counter_rng.h"

namespace ftq {
namespace {

using crng::LaneKeys;
using crng::Normal;
using crng::NormalPair;

std::uint64_t BitsOf(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(CounterRng, UniformBitsAreRngsStream) {
  for (std::uint64_t stream : {0ULL, 1ULL, 77ULL, 123456789ULL}) {
    Rng rng(2024, stream);
    const std::uint64_t key = StreamKey(2024, stream);
    for (std::uint64_t n = 0; n < 100; ++n) EXPECT_EQ(crng::UniformBits(key, n), rng.NextU64());
  }
}

TEST(CounterRng, SameSeedStreamAndIndexGiveTheSameBits) {
  // any evaluation order, any repetition: a pure function of (seed, stream, j)
  for (std::uint64_t j : {0ULL, 1ULL, 17ULL, 900001ULL, 0xFFFFFFFFFULL}) {
    const double a = Normal(StreamKey(5, 9), j);
    (void)Normal(StreamKey(5, 10), j + 1);
    EXPECT_EQ(BitsOf(a), BitsOf(Normal(StreamKey(5, 9), j)));
  }
  EXPECT_NE(BitsOf(Normal(StreamKey(5, 9), 3)), BitsOf(Normal(StreamKey(6, 9), 3)));
  EXPECT_NE(BitsOf(Normal(StreamKey(5, 9), 3)), BitsOf(Normal(StreamKey(5, 8), 3)));
}

/// Every lane of a Pack is the scalar path's deviate, bit for bit (the reference path draws the
/// numbers the batched path draws).
template <int L>
void ExpectLanesMatchScalar() {
  LaneKeys<Pack<L>> keys;
  for (int l = 0; l < L; ++l) keys.Set(l, StreamKey(3, 1000 + 37 * l));
  for (std::uint64_t p = 0; p < 20000; p += 7) {
    Pack<L> z0, z1;
    NormalPair(keys, p, z0, z1);
    for (int l = 0; l < L; ++l) {
      ASSERT_EQ(BitsOf(z0[l]), BitsOf(Normal(keys.Get(l), 2 * p))) << "lane " << l << " pair " << p;
      ASSERT_EQ(BitsOf(z1[l]), BitsOf(Normal(keys.Get(l), 2 * p + 1)))
          << "lane " << l << " pair " << p;
    }
  }
}
TEST(CounterRng, VectorLanesAreTheScalarBits) {
  ExpectLanesMatchScalar<16>();
  ExpectLanesMatchScalar<8>();
  ExpectLanesMatchScalar<1>();
}

TEST(CounterRng, BoxMullerAgreesWithLibm) {
  // the vector kernels are within 1 ulp of libm's log/sin/cos on this range, so each deviate is
  // within a few ulp of Box–Muller evaluated with libm on the same uniforms
  const std::uint64_t key = StreamKey(11, 4);
  for (std::uint64_t p = 0; p < 50000; ++p) {
    const auto open = [](std::uint64_t b) {
      return (static_cast<double>(b >> 12) + 0.5) * 0x1p-52;
    };
    const double u1 = open(crng::UniformBits(key, 2 * p));
    const double u2 = open(crng::UniformBits(key, 2 * p + 1));
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double z0 = r * std::cos(2 * M_PI * (u2 - 0.5)), z1 = r * std::sin(2 * M_PI * (u2 - 0.5));
    constexpr double kTol = 1e-14;  // absolute; |z| ≤ 8.6
    ASSERT_NEAR(Normal(key, 2 * p), z0, kTol);
    ASSERT_NEAR(Normal(key, 2 * p + 1), z1, kTol);
  }
}

TEST(CounterRng, StandardNormalMoments) {
  // N deviates of one stream: mean, variance, skewness, kurtosis and the 3σ tail within 5 standard
  // errors (the standard errors of the sample moments of N(0,1): 1, √2, √6, √24 over √N)
  constexpr int kN = 1 << 20;
  constexpr double kSigmas = 5.0;
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  int tail = 0;
  const std::uint64_t key = StreamKey(1, 0);
  for (int j = 0; j < kN; ++j) {
    const double z = Normal(key, j);
    s1 += z;
    s2 += z * z;
    s3 += z * z * z;
    s4 += z * z * z * z;
    tail += std::fabs(z) > 3.0;
  }
  const double se = 1.0 / std::sqrt(static_cast<double>(kN));
  EXPECT_NEAR(s1 / kN, 0.0, kSigmas * se);
  EXPECT_NEAR(s2 / kN, 1.0, kSigmas * std::sqrt(2.0) * se);
  EXPECT_NEAR(s3 / kN, 0.0, kSigmas * std::sqrt(15.0) * se);   // Var(z³) = 15
  EXPECT_NEAR(s4 / kN, 3.0, kSigmas * std::sqrt(96.0) * se);   // Var(z⁴) = 105 − 9
  const double p3 = 0.0026997960632601866;  // P(|z| > 3)
  EXPECT_NEAR(static_cast<double>(tail) / kN, p3, kSigmas * std::sqrt(p3 * (1 - p3)) * se);
}

TEST(CounterRng, NoCorrelationBetweenStreamsStepsOrPairHalves) {
  // sample correlations of N pairs are ≈ N(0, 1/N) when independent: |ρ| < 5/√N
  constexpr int kN = 200000;
  constexpr double kTol = 5.0 / 447.2135954999579;  // 5/√N
  const auto corr = [](const std::vector<double>& a, const std::vector<double>& b) {
    double sab = 0, saa = 0, sbb = 0, sa = 0, sb = 0;
    const double n = static_cast<double>(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      sa += a[i];
      sb += b[i];
    }
    const double ma = sa / n, mb = sb / n;
    for (size_t i = 0; i < a.size(); ++i) {
      sab += (a[i] - ma) * (b[i] - mb);
      saa += (a[i] - ma) * (a[i] - ma);
      sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
  };
  std::vector<double> a(kN), b(kN), c(kN), d(kN), e(kN), f(kN);
  constexpr int kPerStep = 18;  // deviates per step of the noise processes
  for (int i = 0; i < kN; ++i) {
    // neighbouring streams (sample indices) at the same counter
    a[i] = Normal(StreamKey(7, i), 5);
    b[i] = Normal(StreamKey(7, i + 1), 5);
    // one stream, the same component at consecutive steps
    c[i] = Normal(StreamKey(7, 3), static_cast<std::uint64_t>(i) * kPerStep + 4);
    d[i] = Normal(StreamKey(7, 3), static_cast<std::uint64_t>(i + 1) * kPerStep + 4);
    // cosine and sine halves of one Box–Muller pair (independent in theory), and squares of them
    e[i] = Normal(StreamKey(8, i), 0);
    f[i] = Normal(StreamKey(8, i), 1);
  }
  EXPECT_LT(std::fabs(corr(a, b)), kTol);
  EXPECT_LT(std::fabs(corr(c, d)), kTol);
  EXPECT_LT(std::fabs(corr(e, f)), kTol);
  for (int i = 0; i < kN; ++i) {
    e[i] *= e[i];
    f[i] *= f[i];
  }
  EXPECT_LT(std::fabs(corr(e, f)), kTol);
  // neighbouring seeds at the same stream and counter
  for (int i = 0; i < kN; ++i) {
    a[i] = Normal(StreamKey(i, 0), 2);
    b[i] = Normal(StreamKey(i + 1, 0), 2);
  }
  EXPECT_LT(std::fabs(corr(a, b)), kTol);
}

}  // namespace
}  // namespace ftq
