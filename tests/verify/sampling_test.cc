// Sampling: reproducible from (seed, index), within the box, shells of exact radius, Sobol balance.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/verify/verify_options.h"

namespace ftq::verify {
namespace {

SamplingOptions Box() {
  SamplingOptions o;
  o.position = {1.0, 2.0, 3.0};
  o.velocity = {0.5, 0.5, 0.0};  // a zero half-width pins that offset
  o.attitude = {0.3, 0.2, 0.1};
  o.body_rates = {1.0, 1.0, 1.0};
  return o;
}

TEST(Sampling, ReproducibleFromSeedAndIndexAlone) {
  for (SampleMode mode : {SampleMode::kUniform, SampleMode::kSobol}) {
    SamplingOptions o = Box();
    o.mode = mode;
    // The same (seed, index) gives the same point whatever was drawn before.
    const OffsetVector a = SampleOffsets(o, 42, 1234);
    for (std::uint64_t i = 0; i < 50; ++i) SampleOffsets(o, 42, i);
    EXPECT_EQ(SampleOffsets(o, 42, 1234), a);
    // Different seeds and indices give different points.
    EXPECT_NE(SampleOffsets(o, 43, 1234), a);
    EXPECT_NE(SampleOffsets(o, 42, 1235), a);
  }
}

TEST(Sampling, OffsetsStayInTheBox) {
  for (SampleMode mode : {SampleMode::kUniform, SampleMode::kSobol}) {
    SamplingOptions o = Box();
    o.mode = mode;
    const OffsetVector h = o.HalfWidths();
    for (std::uint64_t i = 0; i < 2000; ++i) {
      const OffsetVector d = SampleOffsets(o, 7, i);
      for (int k = 0; k < kOffsetDims; ++k) {
        ASSERT_LE(std::fabs(d[k]), h[k]) << "sample " << i << " dim " << k;
      }
      ASSERT_EQ(d[5], 0.0);
    }
  }
}

// A Sobol net fills the unit box evenly: with 2^10 points every one-dimensional half holds
// exactly half of them (a (t, m, s)-net property that a digital shift preserves), while uniform
// random points deviate by about √N/2 = 16.
TEST(Sampling, SobolIsBalancedPerDimension) {
  SamplingOptions o = Box();
  o.mode = SampleMode::kSobol;
  const int n = 1024;
  // Points 1..1024 of the sequence are indices 0..1023; together with point 0 they would be a net,
  // so counts are exact up to the one point that is missing.
  for (int d = 0; d < kOffsetDims; ++d) {
    int positive = 0;
    for (int i = 0; i < n; ++i) {
      Rng rng(3, i);
      positive += UnitSample(o, 3, i, rng)[d] >= 0.0;
    }
    EXPECT_NEAR(positive, n / 2, 1) << "dimension " << d;
  }
}

TEST(Sampling, ShellsHaveExactRadiusOnALogGrid) {
  SamplingOptions o;
  o.shells = 5;
  o.shell_min = 0.01;
  o.shell_max = 100.0;
  const double expected[5] = {0.01, 0.1, 1.0, 10.0, 100.0};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(ShellRadius(o, k), expected[k], 1e-12 * expected[k]);
  for (SampleMode mode : {SampleMode::kUniform, SampleMode::kSobol}) {
    o.mode = mode;
    for (std::uint64_t i = 0; i < 100; ++i) {
      const OffsetVector d = SampleOffsets(o, 9, i);
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      EXPECT_EQ(ShellOf(o, i), static_cast<int>(i % 5));
      EXPECT_NEAR(r, expected[i % 5], 1e-12 * expected[i % 5]);
      EXPECT_LE(std::fabs(d[6]), o.attitude[0]);  // the other offsets come from their boxes
    }
  }
  EXPECT_EQ(o.HalfWidths()[0], 100.0);
}

// Directions are uniform on the sphere: the mean of each component over many shell samples is 0
// and the mean of its square is 1/3 (tolerance: 5 standard errors at N = 4000).
TEST(Sampling, ShellDirectionsAreIsotropic) {
  SamplingOptions o;
  o.shells = 1;
  o.shell_min = o.shell_max = 1.0;
  const int n = 4000;
  double mean[3] = {}, mean_sq[3] = {};
  for (int i = 0; i < n; ++i) {
    const OffsetVector d = SampleOffsets(o, 11, i);
    for (int k = 0; k < 3; ++k) {
      mean[k] += d[k] / n;
      mean_sq[k] += d[k] * d[k] / n;
    }
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(mean[k], 0.0, 5 * std::sqrt(1.0 / 3.0 / n));
    EXPECT_NEAR(mean_sq[k], 1.0 / 3.0, 5 * std::sqrt(4.0 / 45.0 / n));
  }
}

TEST(Sampling, ApplyOffsetsAddsThemAndKeepsTheEstimates) {
  InitialState base;
  base.position = {1, 2, 3};
  base.theta_hat = {0.5, 0.5, 0.5};
  const OffsetVector d = SampleOffsets(Box(), 1, 0);
  const InitialState s = ApplyOffsets(base, d);
  EXPECT_EQ(s.theta_hat, base.theta_hat);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(s.position[k], base.position[k] + d[k]);
    EXPECT_EQ(s.velocity[k], d[3 + k]);
    EXPECT_EQ(s.attitude[k], d[6 + k]);
    EXPECT_EQ(s.body_rates[k], d[9 + k]);
  }
}

TEST(Sampling, ValidateNamesTheField) {
  SamplingOptions o;
  o.velocity = {0.1, -0.1, 0.1};
  try {
    o.Validate();
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "sampling.velocity");
    EXPECT_NE(std::string(e.what()).find("-0.1"), std::string::npos) << e.what();
  }
  o = SamplingOptions{};
  o.shells = 3;
  o.shell_max = 0.001;
  EXPECT_THROW(o.Validate(), FieldError);
}

}  // namespace
}  // namespace ftq::verify
