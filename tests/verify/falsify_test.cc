// Falsification: the box search finds a planted worst case; failures never reach NLopt; results do
// not depend on threads; on the closed loop the found case replays with the same score.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "ftq/scenario_io.h"
#include "ftq/verify/falsify.h"

namespace ftq::verify {
namespace {

// A smooth bump of height 5 at u* plus a gentle tilt that leads a far start uphill.
const std::vector<double> kPlanted{0.4, -0.3, 0.7};
double Bump(const std::vector<double>& u) {
  double d2 = 0.0, tilt = 0.0;
  for (size_t i = 0; i < u.size(); ++i) {
    d2 += (u[i] - kPlanted[i]) * (u[i] - kPlanted[i]);
    tilt -= 0.01 * std::fabs(u[i] - kPlanted[i]);
  }
  return 5.0 * std::exp(-d2 / 0.3) + tilt;
}

FalsificationOptions Search(int evaluations) {
  FalsificationOptions o;
  o.evaluations = evaluations;
  o.xtol = 1e-6;
  o.initial_step = 0.3;
  return o;
}

TEST(Falsify, FindsAPlantedWorstCase) {
  for (const char* algorithm : {"LN_SBPLX", "LN_NELDERMEAD", "LN_BOBYQA"}) {
    FalsificationOptions o = Search(400);
    o.algorithm = algorithm;
    const auto runs = MaximizeFromStarts(Bump, {{0.0, 0.0, 0.0}, {-0.9, 0.9, -0.9}}, o, 1);
    ASSERT_EQ(runs.size(), 2u);
    const BoxSearchRun& best = runs[0].best_value > runs[1].best_value ? runs[0] : runs[1];
    // Found to the accuracy the stopping rule allows (xtol 1e-6, a smooth peak): 1e-3 is generous.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(best.best[i], kPlanted[i], 1e-3) << algorithm;
    EXPECT_NEAR(best.best_value, 5.0, 1e-4) << algorithm;
    EXPECT_GT(best.best_value, best.start_value);
    EXPECT_LE(best.evaluations, 400);
    EXPECT_GT(best.evaluations, 1);
  }
}

TEST(Falsify, StaysInTheBoxAndCountsFailures) {
  std::atomic<int> calls{0};
  const BoxObjective f = [&](const std::vector<double>& u) -> double {
    ++calls;
    for (double x : u) {
      if (x < -1.0 || x > 1.0) ADD_FAILURE() << "point outside the unit box: " << x;
    }
    if (u[0] > 0.5) throw std::runtime_error("simulation failed");
    return u[0];  // the maximum on the box is at the edge u0 = 1, but u0 > 0.5 fails
  };
  const auto runs = MaximizeFromStarts(f, {{0.0, 0.0}}, Search(60), 1);
  EXPECT_GT(runs[0].failed, 0);  // it tried beyond 0.5 and survived
  EXPECT_LE(runs[0].best_value, 0.5);
  EXPECT_GT(runs[0].best_value, 0.3);
  EXPECT_EQ(runs[0].evaluations, calls.load());
}

TEST(Falsify, SameResultForAnyThreadCount) {
  const std::vector<std::vector<double>> starts{{0.1, 0.1, 0.1}, {-0.5, 0.2, 0.3}, {0.9, -0.9, 0.0}};
  const auto a = MaximizeFromStarts(Bump, starts, Search(80), 1);
  const auto b = MaximizeFromStarts(Bump, starts, Search(80), 2);
  for (size_t i = 0; i < starts.size(); ++i) {
    EXPECT_EQ(a[i].best, b[i].best);
    EXPECT_EQ(a[i].best_value, b[i].best_value);
    EXPECT_EQ(a[i].evaluations, b[i].evaluations);
  }
}

// On the closed loop (short horizon, few evaluations): the search never loses its start, and the
// best point, simulated again in one batch, has exactly the score the search saw.
TEST(Falsify, SettlingSearchReplaysItsBestPoint) {
  Scenario s = DefaultScenario();
  s.trajectory.type = TrajectoryType::kSetpoint;
  s.simulation.t_end = 1.0;
  VerifyOptions o;
  o.samples = 8;
  o.sampling.velocity = {0, 0, 0};
  o.sampling.body_rates = {0, 0, 0};
  o.settling.attitude = 0.2;
  o.falsification.starts = 2;
  o.falsification.evaluations = 8;
  o.lyapunov.runs = 0;
  const VerifyProblem p = VerifyProblem::Make(s, o);
  const std::vector<SampleOutcome> mc = RunSettlingStudy(p);
  const FalsificationResult f = FalsifySettling(p, VectorRecords<SampleOutcome>(mc));
  ASSERT_EQ(f.runs.size(), 2u);
  EXPECT_EQ(f.dims.size(), 6u);  // Δp and ΔΘ; Δv, ΔΩ have zero width
  EXPECT_GE(f.best_run, 0);
  for (const FalsificationRun& r : f.runs) {
    EXPECT_GE(r.search.best_value, r.search.start_value);
    EXPECT_EQ(r.best.score, r.search.best_value);
    EXPECT_LE(r.search.evaluations, 8);
  }
  // The first start is the worst Monte-Carlo sample (its unit coordinates Δ/h map back to Δ up to
  // rounding, so its score is compared with a tolerance of one RK4 step).
  size_t worst = 0;
  for (size_t i = 0; i < mc.size(); ++i) worst = mc[i].score > mc[worst].score ? i : worst;
  EXPECT_EQ(f.runs[0].start_sample, mc[worst].index);
  EXPECT_NEAR(f.runs[0].search.start_value, mc[worst].score, s.simulation.dt + 1e-12);
}

}  // namespace
}  // namespace ftq::verify
