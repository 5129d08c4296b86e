// The zero-order hold of SPEC §4 (controller.control_rate > 0): U1..U4 computed at the ticks
// t_c = t_0 + k·T_c and held, the controller states (ϑ̂, θ̂, ζ1, ζ2) advanced by one forward-Euler
// step per tick. These tests fail on a hold whose controller states do not move.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ftq/scenario_io.h"
#include "test_util.h"

namespace ftq {
namespace {

Scenario Hover(double t_end) {
  Scenario s = LoadScenario(std::string(FTQ_SCENARIO_DIR) + "/hover.yaml");
  s.simulation.t_end = t_end;
  return s;
}

InstanceResult Fly(Scenario s, double control_rate) {
  s.controller.control_rate = control_rate;
  return SimulateBatch(ProblemFromScenario(s, false)).instances[0];
}

TEST(ZeroOrderHold, ControlsArePiecewiseConstantAtTheControllerRate) {
  Scenario s = Hover(2.0);
  s.simulation.record_interval = s.simulation.dt;
  s.controller.control_rate = 200.0;  // 5 ms: 5 RK4 steps per tick
  const BatchResult r = SimulateBatch(ProblemFromScenario(s));
  ASSERT_FALSE(r.instances[0].diverged());
  const auto& rows = r.recordings[0].rows;
  int changes_inside = 0, changes_at_ticks = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const bool changed = rows[i][19] != rows[i - 1][19];
    (i % 5 == 0 ? changes_at_ticks : changes_inside) += changed;
  }
  EXPECT_EQ(changes_inside, 0) << "U1 must be held between ticks";
  EXPECT_GT(changes_at_ticks, 100);
  EXPECT_NEAR(r.instances[0].final_state[kPos + 2], 1.0, 0.05);  // the set-point is reached
}

// The adaptive estimates and the command filter move under the hold, and end where the continuous
// law's end (up to the O(T_c) of the discretisation). A hold with frozen states leaves them at
// their initial values (ϑ̂ = θ̂ = 0, ζ1 = Θ_d(0), ζ2 = 0) and fails every line.
TEST(ZeroOrderHold, ControllerStatesAdvanceLikeTheContinuousLaw) {
  Scenario s = Hover(0.5);  // mid-transient: the filter state and Θ̇_d are far from zero
  s.initial.position = {0.4, -0.3, 0.0};
  const InstanceResult cont = Fly(s, 0.0);
  const InstanceResult h500 = Fly(s, 500.0), h1000 = Fly(s, 1000.0);
  ASSERT_FALSE(cont.diverged());
  ASSERT_FALSE(h500.diverged());
  ASSERT_FALSE(h1000.diverged());
  const char* names[4] = {"vartheta_hat", "theta_hat", "zeta1", "zeta2"};
  for (int g = 0; g < 4; ++g) {
    const int first = kVarthetaHat + 3 * g;
    double c_norm = 0, d500 = 0, d1000 = 0;
    for (int i = first; i < first + 3; ++i) {
      c_norm += cont.final_state[i] * cont.final_state[i];
      d500 += std::pow(h500.final_state[i] - cont.final_state[i], 2);
      d1000 += std::pow(h1000.final_state[i] - cont.final_state[i], 2);
    }
    c_norm = std::sqrt(c_norm);
    d500 = std::sqrt(d500) / c_norm;
    d1000 = std::sqrt(d1000) / c_norm;
    std::printf("%s: |continuous| %.4g, relative difference 500 Hz %.3g, 1 kHz %.3g\n", names[g],
                c_norm, d500, d1000);
    // the continuous value is far from zero (and ϑ̂, θ̂, ζ2 start at zero), so a frozen state fails
    ASSERT_GT(c_norm, 1e-3) << names[g];
    // O(T_c): measured 0.1–8 % at 500 Hz, and smaller at 1 kHz
    constexpr double kRelTol500 = 0.1;
    EXPECT_LT(d500, kRelTol500) << names[g];
    EXPECT_LT(d1000, d500) << names[g];
  }
}

/// Largest plant-state difference between the hold at T_c and the continuous law at t_end.
double HoldError(const Scenario& s, const InstanceResult& cont, double period) {
  const InstanceResult h = Fly(s, 1.0 / period);
  EXPECT_FALSE(h.diverged()) << "T_c = " << period;
  double e = 0;
  for (int i = 0; i < 12; ++i) e = std::max(e, std::fabs(h.final_state[i] - cont.final_state[i]));
  return e;
}

// Forward Euler of the controller states and a held U are both first order in T_c, so the hold's
// distance to the continuous law halves with T_c: observed order log2(e(2T)/e(T)) ≈ 1, down to
// T_c = dt (where the hold still differs from the continuous law by O(dt)).
TEST(ZeroOrderHold, ConvergesToTheContinuousLawAtFirstOrder) {
  Scenario s = Hover(1.0);
  s.initial.position = {0.4, -0.3, 0.0};
  s.initial.attitude = {0.1, -0.05, 0.2};
  const InstanceResult cont = Fly(s, 0.0);
  ASSERT_FALSE(cont.diverged());
  const double dt = s.simulation.dt;
  std::vector<double> err;
  for (int m : {8, 4, 2, 1}) err.push_back(HoldError(s, cont, m * dt));
  for (size_t i = 0; i + 1 < err.size(); ++i) {
    const double order = std::log2(err[i] / err[i + 1]);
    std::printf("T_c = %d dt: error %.3e, observed order %.3f\n", 8 >> i, err[i], order);
    // first order ± the higher-order terms still visible at these periods
    constexpr double kOrderTol = 0.25;
    EXPECT_NEAR(order, 1.0, kOrderTol) << "between T_c = " << (8 >> i) << " dt and half of it";
  }
  std::printf("T_c = 1 dt: error %.3e\n", err.back());
}

// The paper flight (Table 1) under a 500 Hz and a 1 kHz hold, up to 29.5 s: its metrics are close
// to the continuous flight's. Not beyond: after the 3 m position jump at 30 s the flight is chaotic
// (a 0.1 mm initial offset changes the 50 s ISE by 14 %), so no discretisation stays close there.
TEST(ZeroOrderHold, HighRatePaperFlightIsCloseToTheContinuousOne) {
  Scenario s = LoadScenario(std::string(FTQ_SCENARIO_DIR) + "/paper.yaml");
  s.simulation.t_end = 29.5;
  const InstanceResult cont = Fly(s, 0.0);
  ASSERT_FALSE(cont.diverged());
  for (double rate : {500.0, 1000.0}) {
    const InstanceResult h = Fly(s, rate);
    ASSERT_FALSE(h.diverged());
    const Metrics &a = h.metrics, &c = cont.metrics;
    const double d[4] = {test::RelDiff(a.ise_position, c.ise_position),
                         test::RelDiff(a.iae_position, c.iae_position),
                         test::RelDiff(a.ise_attitude, c.ise_attitude),
                         test::RelDiff(a.control_effort_thrust, c.control_effort_thrust)};
    std::printf("%g Hz: ISE pos %.5g (continuous %.5g), IAE pos %.3g, ISE att %.3g, effort %.3g\n",
                rate, a.ise_position, c.ise_position, d[1], d[2], d[3]);
    // measured 1.1–1.6 % at 500 Hz and 1 kHz; a frozen-state hold is off by 4700 % (ISE pos)
    constexpr double kTol = 0.03;
    for (double x : d) EXPECT_LT(x, kTol) << rate << " Hz";
    EXPECT_GT(d[0], 0.0) << "the hold must not be the continuous law";
  }
}

TEST(ZeroOrderHold, BatchRejectsMixedControllerRates) {
  Scenario s;
  s.simulation.t_end = 0.1;
  BatchProblem pb = ProblemFromScenario(s, false);
  pb.instances.push_back(pb.instances[0]);
  pb.instances[1].controller.control_rate = 100.0;
  EXPECT_THROW(SimulateBatch(pb), FieldError);
  // a hold at T_c = dt is not the continuous law either
  pb.instances[1].controller.control_rate = 1.0 / s.simulation.dt;
  EXPECT_THROW(SimulateBatch(pb), FieldError);
}

}  // namespace
}  // namespace ftq
