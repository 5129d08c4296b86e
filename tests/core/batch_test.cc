// The batched structure-of-arrays path against the reference path, thread-count independence, and
// divergence reporting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ftq/random.h"
#include "ftq/scenario_io.h"
#include "test_util.h"

namespace ftq {
namespace {

/// A batch of distinct closed loops: own gains, plant, initial state and trajectory each.
BatchProblem MixedProblem(int n, double t_end) {
  BatchProblem pb;
  pb.simulation.t_end = t_end;
  pb.simulation.record_interval = 0.01;
  TrajectorySpec paper, helix, eight, point;
  helix.type = TrajectoryType::kHelix;
  helix.radius = 1.5;
  eight.type = TrajectoryType::kFigureEight;
  point.type = TrajectoryType::kSetpoint;
  point.position = {0.5, -0.5, 1.0};
  pb.trajectories = {paper, helix, eight, point};
  for (int i = 0; i < n; ++i) {
    Rng rng(7, i);
    Instance in;
    in.trajectory = i % 4;
    in.gains.rho11 = {rng.Uniform(15, 30), rng.Uniform(15, 30), rng.Uniform(15, 30)};
    in.gains.lambda11 = {rng.Uniform(3, 8), rng.Uniform(3, 8), rng.Uniform(3, 8)};
    in.gains.lambda21 = {rng.Uniform(3, 8), rng.Uniform(3, 8), rng.Uniform(3, 8)};
    in.gains.mu = rng.Uniform(1.005, 1.3);
    in.gains.nu = rng.Uniform(0.7, 0.995);
    in.gains.eps1 = rng.Uniform(0.05, 0.3);
    in.plant.mass = rng.Uniform(0.45, 0.55);
    in.plant.drag_coefficient = rng.Uniform(0, 2e-3);
    in.controller.switching = i % 5 == 0 ? Switching::kNorm : Switching::kPerComponent;
    in.plant.gyro = i % 7 == 0 ? GyroModel::kPaper : GyroModel::kSigned;
    in.plant.actuator_limits = i % 3 == 0;
    in.controller_model = in.plant;
    in.controller_model->mass = 0.5;  // the controller believes the nominal mass
    for (int j = 0; j < 3; ++j) {
      in.initial.position[j] = rng.Uniform(-0.3, 0.3);
      in.initial.velocity[j] = rng.Uniform(-0.2, 0.2);
      in.initial.attitude[j] = rng.Uniform(-0.1, 0.1);
    }
    if (i % 6 == 1) {
      in.disturbances.gust_sigma = {0.2, 0.2, 0.1};
      in.disturbances.noise_position = {1e-3, 1e-3, 1e-3};
      in.noise_stream = i;
    }
    pb.instances.push_back(in);
  }
  return pb;
}

void ExpectClose(const Metrics& a, const Metrics& b, double tol, int i) {
  EXPECT_LE(test::WorstMetricDiff(a, b), tol) << "instance " << i;
}

TEST(Batch, AgreesWithReferenceOnEveryInstance) {
  const BatchProblem pb = MixedProblem(21, 3.0);  // 21: the last block has padding lanes
  const BatchResult batch = SimulateBatch(pb);
  // The paths differ only in pow vs exp(log) and the factorised RBF sum (a few ulp per call);
  // over 3000 steps of a contracting loop that stays far below 1e-12 relative.
  constexpr double kRel = 1e-12;
  double worst = 0;
  for (int i = 0; i < static_cast<int>(pb.instances.size()); ++i) {
    const InstanceResult ref =
        SimulateReference(pb.instances[i], pb.trajectories[pb.instances[i].trajectory], pb.simulation);
    const InstanceResult& b = batch.instances[i];
    ASSERT_EQ(ref.status, b.status) << i;
    for (int j = 0; j < kStateSize; ++j) {
      const double d = test::RelDiff(ref.final_state[j], b.final_state[j], 1.0);
      worst = std::max(worst, d);
      EXPECT_LE(d, kRel) << "instance " << i << " state " << j;
    }
    ExpectClose(ref.metrics, b.metrics, kRel, i);
  }
  std::printf("largest batched/reference state difference: %.2e relative\n", worst);
}

TEST(Batch, OneThreadEqualsTwoThreadsBitForBit) {
  BatchProblem pb = MixedProblem(64, 2.0);
  pb.record = {0, 17, 63};
  const BatchResult one = SimulateBatch(pb, {.threads = 1});
  const BatchResult two = SimulateBatch(pb, {.threads = 2});
  ASSERT_EQ(one.instances.size(), two.instances.size());
  for (size_t i = 0; i < one.instances.size(); ++i) {
    EXPECT_EQ(std::memcmp(&one.instances[i].metrics, &two.instances[i].metrics, sizeof(Metrics)), 0) << i;
    EXPECT_EQ(one.instances[i].final_state, two.instances[i].final_state) << i;
  }
  for (size_t r = 0; r < one.recordings.size(); ++r) {
    ASSERT_EQ(one.recordings[r].rows.size(), two.recordings[r].rows.size());
    EXPECT_EQ(std::memcmp(one.recordings[r].rows.data(), two.recordings[r].rows.data(),
                          one.recordings[r].rows.size() * sizeof(RecordRow)),
              0);
  }
}

TEST(Batch, RecordingHasTheDocumentedRowsAndStartsAtZero) {
  Scenario s;
  s.simulation.t_end = 1.0;
  const BatchResult r = SimulateBatch(ProblemFromScenario(s));
  ASSERT_EQ(r.recordings.size(), 1u);
  const auto& rows = r.recordings[0].rows;
  ASSERT_EQ(rows.size(), 101u);  // every 10 ms from 0 to 1 s inclusive
  EXPECT_EQ(rows[0][0], 0.0);
  EXPECT_NEAR(rows[100][0], 1.0, 1e-12);
  EXPECT_NEAR(rows[0][19], s.plant.mass * s.plant.gravity * 3.5, 1.0) << "U1 at t=0 lifts off";
}

TEST(Divergence, LiteralPaperConfigurationDivergesNearTheTwentySecondCorner) {
  const Scenario s = LoadScenario(std::string(FTQ_SCENARIO_DIR) + "/paper-literal.yaml");
  ASSERT_FALSE(s.controller.safeguard);
  BatchProblem pb = ProblemFromScenario(s);
  pb.simulation.t_end = 25.0;
  const BatchResult r = SimulateBatch(pb);
  const InstanceResult& in = r.instances[0];
  ASSERT_TRUE(in.diverged());
  EXPECT_GE(in.diverged_at, 20.0);
  EXPECT_LE(in.diverged_at, 21.0);
  EXPECT_NE(in.cause, DivergenceCause::kNone);
  EXPECT_FALSE(DescribeCause(in, pb.simulation).empty());
  const double* m = reinterpret_cast<const double*>(&in.metrics);
  for (size_t i = 0; i < offsetof(Metrics, position_settled) / sizeof(double); ++i) {
    EXPECT_TRUE(std::isfinite(m[i])) << "metric field " << i;
  }
  for (double x : in.final_state) EXPECT_TRUE(std::isfinite(x));
  for (const RecordRow& row : r.recordings[0].rows) {
    for (double x : row) ASSERT_TRUE(std::isfinite(x)) << "t " << row[0];
    EXPECT_LT(row[0], in.diverged_at + 1e-12);
  }
  // the safeguarded paper scenario flies the same corner
  const InstanceResult safe = SimulateReference(InstanceFromScenario(DefaultScenario()),
                                                DefaultScenario().trajectory, pb.simulation);
  EXPECT_FALSE(safe.diverged());
}

TEST(Divergence, EachCauseIsReportedAndStopsOnlyItsInstance) {
  BatchProblem pb;
  pb.simulation.t_end = 2.0;
  TrajectorySpec point;
  point.type = TrajectoryType::kSetpoint;
  pb.trajectories = {point};
  Instance calm;
  Instance far = calm;
  far.initial.position = {150.0, 0.0, 0.0};  // error above the 100 m bound from the start
  Instance tilted = calm;
  tilted.initial.attitude = {0.0, 1.5, 0.0};
  tilted.initial.body_rates = {0.0, 30.0, 0.0};  // pitches through 89 deg
  pb.instances = {calm, far, tilted, calm};
  const BatchResult r = SimulateBatch(pb);
  EXPECT_FALSE(r.instances[0].diverged());
  EXPECT_FALSE(r.instances[3].diverged());
  ASSERT_TRUE(r.instances[1].diverged());
  EXPECT_EQ(r.instances[1].cause, DivergenceCause::kPositionError);
  EXPECT_EQ(r.instances[1].diverged_at, 0.0);
  EXPECT_NEAR(r.instances[1].cause_value, 150.0, 1e-9);
  ASSERT_TRUE(r.instances[2].diverged());
  EXPECT_EQ(r.instances[2].cause, DivergenceCause::kAttitudeLimit);
  EXPECT_GE(r.instances[2].cause_value, 89.0);
  // the calm instances are untouched by their diverging neighbours in the same block
  const InstanceResult alone = SimulateReference(calm, point, pb.simulation);
  EXPECT_LE(test::RelDiff(alone.metrics.ise_position, r.instances[3].metrics.ise_position, 1e-12), 1e-12);
}

TEST(Disturbances, ZeroSigmaReproducesTheNominalRunExactly) {
  Scenario s;
  s.simulation.t_end = 2.0;
  BatchProblem a = ProblemFromScenario(s, false), b = a;
  b.instances[0].disturbances.seed = 99;  // a different seed with every σ = 0 draws nothing
  b.instances[0].noise_stream = 5;
  const auto ra = SimulateBatch(a), rb = SimulateBatch(b);
  EXPECT_EQ(std::memcmp(&ra.instances[0].metrics, &rb.instances[0].metrics, sizeof(Metrics)), 0);
}

TEST(Disturbances, StreamsAreReproducibleAndDistinct) {
  Scenario s;
  s.simulation.t_end = 2.0;
  s.disturbances.gust_sigma = {0.3, 0.3, 0.3};
  BatchProblem pb = ProblemFromScenario(s, false);
  pb.instances[0].noise_stream = 3;
  pb.instances.push_back(pb.instances[0]);
  pb.instances.push_back(pb.instances[0]);
  pb.instances[2].noise_stream = 4;
  const auto r = SimulateBatch(pb);
  EXPECT_EQ(r.instances[0].metrics.ise_position, r.instances[1].metrics.ise_position);
  EXPECT_NE(r.instances[0].metrics.ise_position, r.instances[2].metrics.ise_position);
  // and the reference path draws the same numbers
  const auto ref = SimulateReference(pb.instances[2], pb.trajectories[0], pb.simulation);
  EXPECT_LE(test::RelDiff(ref.metrics.ise_position, r.instances[2].metrics.ise_position, 1e-9), 1e-12);
}

TEST(Disturbances, AnInstanceDrawsTheSameBitsInAnyLaneAndBlock) {
  // the noise of a block is drawn for all lanes at once from (seed, stream, step): which lane, which
  // block width and which neighbours an instance has changes no bit of its flight
  Scenario s;
  s.simulation.t_end = 1.0;
  s.disturbances.gust_sigma = {0.3, 0.2, 0.1};
  s.disturbances.torque_sigma = {1e-3, 1e-3, 0.0};
  s.disturbances.noise_attitude = {1e-3, 0.0, 1e-3};
  s.disturbances.noise_body_rates = {0.0, 2e-3, 0.0};
  BatchProblem alone = ProblemFromScenario(s, false);
  alone.instances[0].noise_stream = 17;
  BatchProblem crowd = alone;
  crowd.instances.assign(37, alone.instances[0]);
  for (int i = 0; i < 37; ++i) {
    crowd.instances[i].noise_stream = 100 + i;
    if (i % 3 == 0) crowd.instances[i].disturbances = DisturbanceParams{};  // quiet neighbours
  }
  crowd.instances[29] = alone.instances[0];
  const auto a = SimulateBatch(alone, {.threads = 1}), c = SimulateBatch(crowd, {.threads = 2});
  EXPECT_EQ(std::memcmp(&a.instances[0].metrics, &c.instances[29].metrics, sizeof(Metrics)), 0);
  EXPECT_EQ(a.instances[0].final_state, c.instances[29].final_state);
  // a quiet lane in a noisy block flies the noise-free bits
  Scenario calm = s;
  calm.disturbances = DisturbanceParams{};
  const auto q = SimulateBatch(ProblemFromScenario(calm, false), {.threads = 1});
  EXPECT_EQ(std::memcmp(&q.instances[0].metrics, &c.instances[3].metrics, sizeof(Metrics)), 0);
}

TEST(Settling, OnTheFlySettlingTimesFollowSpec6) {
  Scenario s;
  s.trajectory.type = TrajectoryType::kSetpoint;
  s.gains.lambda11 = s.gains.lambda21 = {5, 5, 5};
  s.initial.position = {0.5, 0.0, 0.0};
  s.simulation.t_end = 6.0;
  BatchProblem pb = ProblemFromScenario(s);
  pb.settling.position = 0.01;
  pb.record = {0};
  pb.simulation.record_interval = pb.simulation.dt;
  const auto r = SimulateBatch(pb);
  const Metrics& m = r.instances[0].metrics;
  ASSERT_TRUE(m.position_settled);
  // recompute from the recorded samples: first time after which every sample is within 1 cm
  double last_above = -1;
  for (const RecordRow& row : r.recordings[0].rows) {
    const double e = std::sqrt(std::pow(row[1] - row[13], 2) + std::pow(row[2] - row[14], 2) +
                               std::pow(row[3] - row[15], 2));
    if (e > 0.01) last_above = row[0];
  }
  EXPECT_NEAR(m.settling_time_position, last_above + pb.simulation.dt, 1e-9);
  EXPECT_GT(m.settling_time_position, 0.1);
  // a horizon that ends before settling reports not settled
  pb.simulation.t_end = 0.5 * m.settling_time_position - std::fmod(0.5 * m.settling_time_position, 0.001);
  pb.record.clear();
  EXPECT_FALSE(SimulateBatch(pb).instances[0].metrics.position_settled);
}

}  // namespace
}  // namespace ftq

