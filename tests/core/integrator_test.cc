// Classical RK4 on the closed loop: halving dt three times must show order 4.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace ftq {
namespace {

/// A closed loop whose right-hand side is smooth along the whole run: ε large enough that every
/// switched term stays on its polynomial branch, NN estimates started away from 0, safeguard off
/// (its max/min are not smooth), and a horizon short enough (16 ms) that no error component crosses
/// zero: sig^(2μ−1) and sig^(2ν−1) have unbounded second derivatives at 0, and a crossing drops
/// RK4's observed order to about 1.5 (measured), so the test checks that none happens.
Scenario SmoothScenario(double dt) {
  Scenario s;
  s.trajectory.type = TrajectoryType::kSetpoint;
  s.trajectory.position = {0.0, 0.0, 0.0};
  s.gains.eps1 = s.gains.eps2 = 50.0;
  s.controller.safeguard = false;
  s.initial.position = {0.02, -0.015, 0.03};
  s.initial.attitude = {0.05, -0.04, 0.03};
  s.initial.vartheta_hat = {1.0, 1.0, 1.0};
  s.initial.theta_hat = {1.0, 1.0, 1.0};
  s.simulation.t_end = 0.016;
  s.simulation.dt = dt;
  s.simulation.record_interval = dt;
  return s;
}

test::State FinalState(double dt) {
  const Scenario s = SmoothScenario(dt);
  Recording rec;
  const InstanceResult r =
      SimulateReference(InstanceFromScenario(s), s.trajectory, s.simulation, &rec);
  EXPECT_FALSE(r.diverged());
  // position and attitude error components keep their initial sign (columns of kRecordHeader)
  for (const RecordRow& row : rec.rows) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT((row[1 + i] - row[13 + i]) * s.initial.position[i], 0.0) << "xi1 crosses 0 at t " << row[0];
      EXPECT_GT((row[7 + i] - row[16 + i]) * (rec.rows[0][7 + i] - rec.rows[0][16 + i]), 0.0)
          << "Z1 crosses 0 at t " << row[0];
    }
  }
  return r.final_state;
}

double MaxDiff(const test::State& a, const test::State& b) {
  double m = 0;
  for (int i = 0; i < kStateSize; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

TEST(Rk4, ObservedOrderIsFourOnASmoothClosedLoop) {
  const double h = 1e-3;
  const test::State x1 = FinalState(h), x2 = FinalState(h / 2), x3 = FinalState(h / 4),
                    x4 = FinalState(h / 8);
  const double e1 = MaxDiff(x1, x2), e2 = MaxDiff(x2, x3), e3 = MaxDiff(x3, x4);
  const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  std::printf("RK4 successive differences %.3e %.3e %.3e, observed orders %.2f %.2f\n", e1, e2, e3,
              order1, order2);
  // Order 4 means each halving divides the difference by 16; allow the pre-asymptotic first pair
  // some slack, but an order-2 (or wrong-stage-time) integrator gives 2, far outside.
  EXPECT_NEAR(order1, 4.0, 0.35);
  EXPECT_NEAR(order2, 4.0, 0.25);
}

}  // namespace
}  // namespace ftq
