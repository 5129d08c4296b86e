// The Ceres refinement on oracles with known minima: convergence, one batched call per Jacobian
// with 2p + 1 points, bounds, and rejected (failed) points.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/tuning/refine.h"

namespace ftq::tuning {
namespace {

/// Rosenbrock's valley in residual form, moved into the unit box: r = (u0 − 0.3, 10 (u1 − u0²)),
/// minimum 0 at u* = (0.3, 0.09).
std::vector<double> Valley(const std::vector<double>& u) { return {u[0] - 0.3, 10.0 * (u[1] - u[0] * u[0])}; }

struct CountingOracle {
  std::vector<size_t> batch_sizes;
  std::function<bool(const std::vector<double>&)> ok = [](const std::vector<double>&) { return true; };
  RefineOracle Get() {
    return [this](const std::vector<std::vector<double>>& points) {
      batch_sizes.push_back(points.size());
      std::vector<RefinePoint> out;
      for (const auto& u : points) {
        RefinePoint p;
        p.residuals = Valley(u);
        p.ok = ok(u);
        out.push_back(p);
      }
      return out;
    };
  }
};

RefineSpec Spec(int iterations) {
  RefineSpec s;
  s.max_iterations = iterations;
  s.step = 1e-4;
  s.function_tolerance = 1e-14;
  return s;
}

/// Central differences on a quadratic residual are exact up to rounding; LM then converges
/// quadratically, so 50 iterations reach 1e-6 easily.
constexpr double kMinimumTol = 1e-6;

TEST(Refine, FindsTheMinimumOfAValley) {
  CountingOracle oracle;
  const RefineSummary s = Refine(oracle.Get(), {0.8, 0.8}, 2, Spec(50));
  ASSERT_TRUE(s.ran);
  EXPECT_NEAR(s.u[0], 0.3, kMinimumTol);
  EXPECT_NEAR(s.u[1], 0.09, kMinimumTol);
  EXPECT_GT(s.ls_cost_before, 1.0);
  EXPECT_LT(s.ls_cost_after, 1e-12);
  EXPECT_GT(s.jacobians, 0);
  EXPECT_EQ(s.oracle_calls, static_cast<int>(oracle.batch_sizes.size()));
  // Each call is either one point (a trial step) or the 2p + 1 = 5 points of a Jacobian.
  int jacobian_calls = 0;
  for (size_t n : oracle.batch_sizes) {
    EXPECT_TRUE(n == 1 || n == 5) << n;
    jacobian_calls += n == 5;
  }
  EXPECT_EQ(jacobian_calls, s.jacobians);
}

TEST(Refine, StaysInTheUnitBox) {
  // Minimum of u0 − 0.3 moved to u0 = −0.2: the best feasible point has u0 on the bound 0.
  CountingOracle oracle;
  RefineOracle shifted = [&](const std::vector<std::vector<double>>& points) {
    std::vector<RefinePoint> out = oracle.Get()(points);
    for (size_t i = 0; i < points.size(); ++i) {
      out[i].residuals = {points[i][0] + 0.2, points[i][1] - 0.5};
      EXPECT_GE(points[i][0], 0.0);
      EXPECT_LE(points[i][1], 1.0);
    }
    return out;
  };
  const RefineSummary s = Refine(shifted, {0.5, 0.5}, 2, Spec(30));
  EXPECT_NEAR(s.u[0], 0.0, kMinimumTol);
  EXPECT_NEAR(s.u[1], 0.5, kMinimumTol);
}

TEST(Refine, RejectsFailedPointsAndStillImproves) {
  // Points with u1 < 0.2 "fail" (as an infeasible T_max would): the refinement stops at the edge.
  CountingOracle oracle;
  oracle.ok = [](const std::vector<double>& u) { return u[1] >= 0.2; };
  const RefineSummary s = Refine(oracle.Get(), {0.8, 0.8}, 2, Spec(50));
  EXPECT_GE(s.u[1], 0.2);
  EXPECT_LT(s.ls_cost_after, s.ls_cost_before);
  EXPECT_TRUE(std::isfinite(s.ls_cost_after));
}

TEST(Refine, AStartThatFailsReturnsTheStart) {
  CountingOracle oracle;
  oracle.ok = [](const std::vector<double>&) { return false; };
  const RefineSummary s = Refine(oracle.Get(), {0.8, 0.8}, 2, Spec(5));
  EXPECT_EQ(s.u, (std::vector<double>{0.8, 0.8}));
  EXPECT_FALSE(s.termination.empty());
}

}  // namespace
}  // namespace ftq::tuning
