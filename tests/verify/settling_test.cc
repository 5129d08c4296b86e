// The settling definition of SPEC §6 on synthetic signals, and against the core's on-the-fly value.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/scenario_io.h"
#include "ftq/simulate.h"
#include "ftq/verify/settling.h"

namespace ftq::verify {
namespace {

std::vector<double> Times(int n, double dt) {
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = k * dt;
  return t;
}

TEST(Settling, SettledFromTheStart) {
  const auto t = Times(5, 0.1);
  const SettlingResult r = SettlingFromSamples(t, {0.01, 0.02, 0.0, 0.05, 0.01}, 0.05);
  EXPECT_TRUE(r.settled);
  EXPECT_EQ(r.time, 0.0);  // e = δ counts as inside (‖e‖ ≤ δ)
}

TEST(Settling, LeavesAndReEnters) {
  const auto t = Times(8, 0.5);
  // inside, outside, inside, outside (last at k = 5), inside from k = 6 on
  const SettlingResult r = SettlingFromSamples(t, {0.0, 1.0, 0.0, 0.0, 2.0, 0.3, 0.1, 0.0}, 0.2);
  EXPECT_TRUE(r.settled);
  EXPECT_DOUBLE_EQ(r.time, 3.0);  // t_6: the first instant after the last excursion
}

TEST(Settling, DecayingExponentialMatchesTheAnalyticCrossing) {
  // e(t) = e^{−t}, δ = e^{−2}: t_s = 2 on a grid that contains it (2 = 200 · 0.01).
  const auto t = Times(1001, 0.01);
  std::vector<double> e;
  for (double x : t) e.push_back(std::exp(-x));
  const SettlingResult r = SettlingFromSamples(t, e, std::exp(-2.0) * (1 + 1e-12));
  EXPECT_TRUE(r.settled);
  EXPECT_NEAR(r.time, 2.0, 1e-12);
}

TEST(Settling, NeverSettles) {
  const auto t = Times(4, 1.0);
  EXPECT_FALSE(SettlingFromSamples(t, {0.0, 0.0, 0.0, 1.0}, 0.5).settled);  // leaves at the end
  EXPECT_FALSE(SettlingFromSamples(t, {1.0, 1.0, 1.0, 1.0}, 0.5).settled);
  EXPECT_FALSE(SettlingFromSamples(t, {0.0, 0.0, 0.0, NAN}, 0.5).settled);  // NaN is not inside
  EXPECT_FALSE(SettlingFromSamples({}, {}, 0.5).settled);
  EXPECT_THROW(SettlingFromSamples(t, {0.0}, 0.5), std::invalid_argument);
}

// The core measures settling at every RK4 step; a recording at every step gives the same samples,
// so the sampled definition must reproduce the core's number exactly.
TEST(Settling, AgreesWithTheCoreOnARecordingAtEveryStep) {
  Scenario s = DefaultScenario();
  s.trajectory.type = TrajectoryType::kSetpoint;
  s.simulation.t_end = 3.0;
  s.simulation.record_interval = s.simulation.dt;
  s.initial.position = {0.3, -0.2, 0.4};
  s.initial.attitude = {0.1, -0.05, 0.2};
  // Position gains well below the attitude loop's so that the run settles (Table 1's equal
  // bandwidths give a limit cycle in regulation; see experiments/verify/REPORT.md).
  s.gains.lambda11 = {2, 2, 2};
  s.gains.lambda21 = {4, 4, 4};
  s.gains.lambda12 = {1, 1, 1};
  s.gains.lambda22 = {1, 1, 1};
  BatchProblem pb = ProblemFromScenario(s, /*record=*/true);
  pb.settling.position = 0.05;
  pb.settling.attitude = 0.2;
  const BatchResult res = SimulateBatch(pb, BatchOptions{1});
  const Metrics& m = res.instances[0].metrics;
  std::vector<double> t, pos_sq, att_sq;
  for (const RecordRow& row : res.recordings[0].rows) {
    t.push_back(row[0]);
    double p = 0.0, a = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double ep = row[1 + i] - row[13 + i];
      double ea = row[7 + i] - row[16 + i];
      if (i == 2) ea = ea - 2.0 * M_PI * std::ceil((ea - M_PI) / (2.0 * M_PI));  // yaw wrap
      p += ep * ep;
      a += ea * ea;
    }
    pos_sq.push_back(p);
    att_sq.push_back(a);
  }
  const SettlingResult rp = SettlingFromSamples(t, pos_sq, 0.05 * 0.05);
  const SettlingResult ra = SettlingFromSamples(t, att_sq, 0.2 * 0.2);
  ASSERT_TRUE(m.position_settled);  // the scenario is chosen so that both settle in 3 s
  ASSERT_TRUE(m.attitude_settled);
  EXPECT_TRUE(rp.settled);
  EXPECT_TRUE(ra.settled);
  EXPECT_NEAR(rp.time, m.settling_time_position, 1e-9);
  EXPECT_NEAR(ra.time, m.settling_time_attitude, 1e-9);
  EXPECT_GT(m.settling_time_position, 0.0);  // the test is not trivially at t = 0
}

}  // namespace
}  // namespace ftq::verify
