// Pieces of the control law of SPEC §4.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/random.h"
#include "test_util.h"

namespace ftq {
namespace {

/// A(z) with per-component switching, as the controller evaluates it.
double A(double z, double eps, double k2, double nu) {
  const double beta1 = -(2.0 - nu) * std::pow(eps, 2 * nu - 2) * k2;
  const double beta2 = -(nu - 1.0) * std::pow(eps, 2 * nu - 4) * k2;
  double s_mu, s_nu;
  ReferenceMath::SigPair(z, 2 * 1.01 - 1, 2 * nu - 1, s_mu, s_nu);
  return SwitchedTerm(z, s_nu, k2, beta1, beta2, std::fabs(z) < eps);
}

TEST(SwitchedTerm, IsContinuousWithContinuousSlopeAtEpsilon) {
  for (double nu : {0.99, 0.8, 0.6}) {
    for (double eps : {0.1, 0.5, 2.0}) {
      const double k2 = 3.0;
      // step small against the curvature (|A''| reaches ~500 inside for ε = 0.1, ν = 0.6), large
      // against rounding (A ~ 1, so ~1e-16 / 1e-9)
      constexpr double kH = 1e-9;
      for (double sign : {1.0, -1.0}) {
        const double e = sign * eps;
        const double inside = A(e - sign * kH, eps, k2, nu), outside = A(e + sign * kH, eps, k2, nu);
        // a jump would show as O(1); continuity leaves O(h · slope)
        EXPECT_NEAR(inside, outside, 10 * kH * k2) << "nu " << nu << " eps " << eps;
        // one-sided differences, each in the direction of increasing |z|; A is odd, so dA/dz is even
        const double slope_in =
            sign * (A(e - sign * kH, eps, k2, nu) - A(e - sign * 3 * kH, eps, k2, nu)) / (2 * kH);
        const double slope_out =
            sign * (A(e + sign * 3 * kH, eps, k2, nu) - A(e + sign * kH, eps, k2, nu)) / (2 * kH);
        EXPECT_NEAR(slope_in, slope_out, 1e-5 * (1 + std::fabs(slope_out))) << "nu " << nu << " eps " << eps;
        // and the slope is the one of −k2 sig^(2ν−1) at ε: −k2 (2ν−1) ε^(2ν−2)
        EXPECT_NEAR(slope_out, -k2 * (2 * nu - 1) * std::pow(eps, 2 * nu - 2), 1e-5 * std::fabs(slope_out));
      }
    }
  }
}

TEST(SwitchedTerm, PrintedFormulaWouldJumpWithoutTheCubicTerm) {
  // Guard against a test that cannot fail: with β2 = 0 the inner branch is linear and the
  // value at ε differs from −k2 ε^(2ν−1) by (ν − 1) k2 ε^(2ν−1) ≠ 0.
  const double eps = 0.5, k2 = 3.0, nu = 0.8;
  const double beta1 = -(2.0 - nu) * std::pow(eps, 2 * nu - 2) * k2;
  EXPECT_GT(std::fabs(eps * beta1 - (-k2 * std::pow(eps, 2 * nu - 1))), 0.1);
}

TEST(FastMath, SigPairAndRbfMatchReference) {
  Rng rng(42, 0);
  constexpr double kRel = 1e-14;  // a few ulp: one log + one exp against pow; the factorised sum
  for (int i = 0; i < 2000; ++i) {
    const double x = rng.Uniform(-40, 40) * (i % 3 == 0 ? 1e-3 : 1.0);
    const double y = rng.Uniform(-8, 8);
    double rm, rn, fm, fn;
    ReferenceMath::SigPair(x, 1.02, 0.98, rm, rn);
    FastMath::SigPair(x, 1.02, 0.98, fm, fn);
    EXPECT_LE(test::RelDiff(rm, fm, 1e-300), kRel) << x;
    EXPECT_LE(test::RelDiff(rn, fn, 1e-300), kRel) << x;
    const double r = ReferenceMath::RbfNormSq(x, y), f = FastMath::RbfNormSq(x, y);
    // absolute floor: terms below 1e-300 underflow differently in the two sums
    // Absolute floor 1e-250: below it the factorised product loses digits to subnormal
    // intermediates (|e| > 26); such a ‖S‖² multiplies O(1) terms and changes nothing.
    EXPECT_LE(std::fabs(r - f), 1e-13 * std::max(r, f) + 1e-250) << x << " " << y << " ref " << r
                                                                   << " fast " << f;
  }
  double m, n;
  FastMath::SigPair(0.0, 1.02, 0.98, m, n);
  EXPECT_EQ(m, 0.0);
  EXPECT_EQ(n, 0.0);
  EXPECT_EQ(FastMath::RbfNormSq(1e6, -1e6), 0.0);
}

TEST(Controller, HoverAtTheSetpointCommandsWeightAndNothingElse) {
  PlantParams p;
  Gains g;
  ControllerOptions c;
  const auto k = MakeKernelParams(p, g, c, p);
  test::State x{};
  DesiredT<double> d{{0, 0, 0}, {0, 0, 0}, 0.0};
  test::State dx{};
  ControlOutput<double> out;
  EvaluateController<ReferenceMath>(k, x.data(), AttitudeTrig<double>(x.data() + kAtt), d, dx.data(), out);
  EXPECT_DOUBLE_EQ(out.u[0], p.mass * p.gravity);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(out.u[i], 0.0);
  for (int i = 12; i < 24; ++i) EXPECT_EQ(dx[i], 0.0);
  EXPECT_EQ(out.asin_ok, 1.0);
}

TEST(Controller, SafeguardKeepsThrustUpAndTiltBounded) {
  PlantParams p;
  Gains g;
  ControllerOptions c;
  const auto k = MakeKernelParams(p, g, c, p);
  test::State x{};
  // far above and beside the target, falling fast: the raw law would command Ũz + g < 0
  x[kPos + 0] = 3.0;
  x[kPos + 2] = 2.0;
  x[kVel + 2] = 1.0;
  DesiredT<double> d{{0, 0, 0}, {0, 0, 0}, 0.0};
  test::State dx{};
  ControlOutput<double> out;
  EvaluateController<ReferenceMath>(k, x.data(), AttitudeTrig<double>(x.data() + kAtt), d, dx.data(), out);
  const double tilt = std::acos(std::cos(out.att_d[0]) * std::cos(out.att_d[1]));
  EXPECT_LE(tilt, c.tilt_max + 1e-12);
  EXPECT_GE(out.u[0], c.kappa * p.mass * p.gravity * (1 - 1e-12));
  EXPECT_LT(out.att_d[1], 0.0) << "pitch towards the target (−x)";
  // without the safeguard the same state commands the wrong pitch sign (SPEC §4)
  c.safeguard = false;
  const auto k_lit = MakeKernelParams(p, g, c, p);
  EvaluateController<ReferenceMath>(k_lit, x.data(), AttitudeTrig<double>(x.data() + kAtt), d, dx.data(), out);
  EXPECT_GT(out.att_d[1], 0.0);
}

}  // namespace
}  // namespace ftq
