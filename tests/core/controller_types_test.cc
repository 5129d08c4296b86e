// Every controller type of SPEC §7 in the simulator: hover equilibrium, a slow helix, the paper
// flight with default gains, the batched path against the reference path per type, grouping into
// blocks independent of threads and neighbours, and the two ftbnn ablations in their documented form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ftq/baselines.h"
#include "ftq/random.h"
#include "ftq/scenario_io.h"
#include "test_util.h"

namespace ftq {
namespace {

constexpr ControllerType kTypes[] = {ControllerType::kFtbnn, ControllerType::kPid,
                                     ControllerType::kSe3};

const char* Name(ControllerType t) { return kControllerTypeNames[static_cast<int>(t)]; }

TEST(ControllerTypes, EveryTypeHoldsTheHoverEquilibrium) {
  for (ControllerType type : kTypes) {
    Scenario s;
    s.controller.type = type;
    s.trajectory.type = TrajectoryType::kSetpoint;
    s.trajectory.position = {0.0, 0.0, 1.0};
    s.initial.position = {0.0, 0.0, 1.0};
    s.plant.drag_coefficient = 0.0;
    s.simulation.t_end = 5.0;
    const Instance in = InstanceFromScenario(s);
    const InstanceResult r = SimulateReference(in, s.trajectory, s.simulation);
    ASSERT_FALSE(r.diverged()) << Name(type);
    // U1 = m g exactly and every other control 0: nothing moves (up to the rounding of g/m·m)
    constexpr double kTol = 1e-12;
    for (int i = 0; i < 12; ++i) {
      EXPECT_NEAR(r.final_state[i], i == kPos + 2 ? 1.0 : 0.0, kTol) << Name(type) << " state " << i;
    }
    EXPECT_LT(r.metrics.max_position, kTol) << Name(type);
    EXPECT_NEAR(r.metrics.max_thrust, s.plant.mass * s.plant.gravity, kTol) << Name(type);
  }
}

TEST(ControllerTypes, EveryTypeTracksASlowHelix) {
  for (ControllerType type : kTypes) {
    Scenario s;
    s.controller.type = type;
    s.trajectory.type = TrajectoryType::kHelix;
    s.trajectory.radius = 1.0;
    s.trajectory.angular_rate = 0.3;
    s.trajectory.climb_rate = 0.1;
    s.initial.position = {1.0, 0.0, 0.0};  // on the helix, at rest (0.3 m/s velocity error)
    s.simulation.t_end = 30.0;
    BatchProblem pb = ProblemFromScenario(s, false);
    pb.settling.position = 0.05;
    const InstanceResult r = SimulateBatch(pb).instances[0];
    ASSERT_FALSE(r.diverged()) << Name(type);
    // within 5 cm of the helix after at most 15 s, and for the rest of the flight
    EXPECT_TRUE(r.metrics.position_settled) << Name(type);
    EXPECT_LT(r.metrics.settling_time_position, 15.0) << Name(type);
  }
}

TEST(ControllerTypes, DefaultGainsOfEveryBaselineFlyThePaperScenarioToTheEnd) {
  for (ControllerType type : {ControllerType::kPid, ControllerType::kSe3}) {
    Scenario s = DefaultScenario();
    s.controller.type = type;
    const InstanceResult r = SimulateBatch(ProblemFromScenario(s, false)).instances[0];
    EXPECT_FALSE(r.diverged()) << Name(type) << ": " << DescribeCause(r, s.simulation);
    // and follow it: the documented RMS position errors are 0.55 m (pid) and 0.54 m (se3)
    EXPECT_LT(r.metrics.rms_position, 0.6) << Name(type);
  }
}

/// A batch mixing every type (and both ablations), each instance with its own plant, gains, initial
/// state and trajectory.
BatchProblem MixedTypes(int n, double t_end) {
  BatchProblem pb;
  pb.simulation.t_end = t_end;
  TrajectorySpec paper, helix, point;
  helix.type = TrajectoryType::kHelix;
  helix.radius = 1.5;
  helix.climb_rate = 0.2;
  point.type = TrajectoryType::kSetpoint;
  point.position = {0.5, -0.5, 1.0};
  point.yaw = 0.3;
  pb.trajectories = {paper, helix, point};
  for (int i = 0; i < n; ++i) {
    Rng rng(23, i);
    Instance in;
    in.controller.type = kTypes[(i / 2) % 3];  // not in step with the trajectory index
    in.trajectory = i % 3;
    in.plant.mass = rng.Uniform(0.45, 0.55);
    in.plant.actuator_limits = i % 4 == 0;
    in.controller_model = in.plant;
    in.controller_model->mass = 0.5;
    for (int j = 0; j < 3; ++j) {
      in.pid.kp_pos[j] = rng.Uniform(2, 6);
      in.pid.ki_att[j] = rng.Uniform(0, 2);
      in.se3.kx[j] = rng.Uniform(1.5, 3);
      in.se3.kr[j] = rng.Uniform(0.5, 2);
      in.initial.position[j] = rng.Uniform(-0.3, 0.3);
      in.initial.velocity[j] = rng.Uniform(-0.2, 0.2);
      in.initial.attitude[j] = rng.Uniform(-0.1, 0.1);
    }
    if (i % 5 == 1) in.controller.network = false;
    if (i % 5 == 2) in.gains.mu = in.gains.nu = 1.0;
    if (i % 7 == 3) {
      in.disturbances.gust_sigma = {0.2, 0.2, 0.1};
      in.disturbances.noise_attitude = {1e-3, 1e-3, 1e-3};
      in.noise_stream = i;
    }
    pb.instances.push_back(in);
  }
  return pb;
}

TEST(ControllerTypes, BatchedPathAgreesWithTheReferencePathForEveryType) {
  const BatchProblem pb = MixedTypes(45, 3.0);  // 15 per type: padded blocks for each
  const BatchResult batch = SimulateBatch(pb);
  // as for ftbnn (batch_test.cc): the vector kernels are within 1 ulp of libm; over 3000 steps of
  // a contracting loop the difference stays far below 1e-12 relative
  constexpr double kRel = 1e-12;
  int per_type[3] = {};
  for (int i = 0; i < static_cast<int>(pb.instances.size()); ++i) {
    const Instance& in = pb.instances[i];
    const InstanceResult ref = SimulateReference(in, pb.trajectories[in.trajectory], pb.simulation);
    const InstanceResult& b = batch.instances[i];
    ASSERT_EQ(ref.status, b.status) << i;
    ++per_type[static_cast<int>(in.controller.type)];
    for (int j = 0; j < kStateSize; ++j) {
      EXPECT_LE(test::RelDiff(ref.final_state[j], b.final_state[j], 1.0), kRel)
          << "instance " << i << " (" << Name(in.controller.type) << ") state " << j;
    }
    EXPECT_LE(test::WorstMetricDiff(ref.metrics, b.metrics), kRel) << i;
  }
  for (int t = 0; t < 3; ++t) EXPECT_GE(per_type[t], 10);
}

TEST(ControllerTypes, GroupingIntoBlocksChangesNoBitForAnyThreadCount) {
  BatchProblem pb = MixedTypes(50, 1.0);
  pb.record = {0, 1, 2, 49};
  const BatchResult one = SimulateBatch(pb, {.threads = 1});
  const BatchResult two = SimulateBatch(pb, {.threads = 2});
  for (size_t i = 0; i < one.instances.size(); ++i) {
    EXPECT_EQ(std::memcmp(&one.instances[i].metrics, &two.instances[i].metrics, sizeof(Metrics)), 0) << i;
    EXPECT_EQ(one.instances[i].final_state, two.instances[i].final_state) << i;
  }
  for (size_t r = 0; r < one.recordings.size(); ++r) {
    ASSERT_EQ(one.recordings[r].rows.size(), two.recordings[r].rows.size());
    EXPECT_EQ(std::memcmp(one.recordings[r].rows.data(), two.recordings[r].rows.data(),
                          one.recordings[r].rows.size() * sizeof(RecordRow)), 0);
  }
  // an instance flies the same bits alone as among other types
  for (int i : {0, 1, 2, 33}) {
    BatchProblem alone = pb;
    alone.instances = {pb.instances[i]};
    alone.record.clear();
    const BatchResult a = SimulateBatch(alone, {.threads = 1});
    EXPECT_EQ(std::memcmp(&a.instances[0].metrics, &one.instances[i].metrics, sizeof(Metrics)), 0) << i;
    EXPECT_EQ(a.instances[0].final_state, one.instances[i].final_state) << i;
  }
}

/// A state away from equilibrium with non-zero NN estimates and filter states.
test::State SomeState() {
  test::State x{};
  const double v[kStateSize] = {0.3, -0.2, 0.9, 0.1, 0.2, -0.3, 0.05, -0.04, 0.2, 0.3, -0.2, 0.1,
                                0.5, 0.6, 0.7, 0.2, 0.3, 0.4, 0.02, -0.03, 0.1, 0.4, -0.5, 0.6};
  for (int i = 0; i < kStateSize; ++i) x[i] = v[i];
  return x;
}

TEST(Ablations, NetworkOffDropsTheEstimatesAndTheRbfTerms) {
  PlantParams p;
  ControllerOptions off;
  off.network = false;
  const auto k_off = MakeKernelParams(p, Gains{}, off, p);
  const auto k_on = MakeKernelParams(p, Gains{}, ControllerOptions{}, p);
  const test::State x = SomeState();
  test::State x0 = x;  // the same state with ϑ̂ = θ̂ = 0
  for (int i = kVarthetaHat; i < kZeta1; ++i) x0[i] = 0.0;
  DesiredT<double> d{{0.1, 0.2, 1.0}, {0.3, -0.1, 0.2}, 0.0, {0, 0, 0}};
  test::State dx_off{}, dx_on{};
  ControlOutput<double> out_off, out_on;
  EvaluateController<ReferenceMath>(k_off, x.data(), AttitudeTrig<double>(x.data() + kAtt), d,
                                    dx_off.data(), out_off);
  EvaluateController<ReferenceMath>(k_on, x0.data(), AttitudeTrig<double>(x0.data() + kAtt), d,
                                    dx_on.data(), out_on);
  // with ϑ̂ = θ̂ = 0 the ‖S‖² ξ2 ϑ̂ terms vanish, so the controls are those of the law without them
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out_off.u[i], out_on.u[i]) << i;
  // and the estimates do not move (network on, they would: ‖S‖² ξ2² > 0)
  for (int i = kVarthetaHat; i < kZeta1; ++i) {
    EXPECT_EQ(dx_off[i], 0.0) << i;
    EXPECT_NE(dx_on[i], 0.0) << i;
  }
  // the filter is untouched by the ablation
  for (int i = kZeta1; i < kStateSize; ++i) EXPECT_EQ(dx_off[i], dx_on[i]) << i;
}

TEST(Ablations, MuEqualsNuEqualsOneIsLinearBackstepping) {
  PlantParams p;
  Gains g;
  g.mu = g.nu = 1.0;
  g.lambda11 = {4.0, 5.0, 6.0};
  g.lambda12 = {1.0, 2.0, 3.0};
  g.lambda21 = {7.0, 8.0, 9.0};
  g.lambda22 = {0.5, 1.5, 2.5};
  g.rho11 = {20.0, 21.0, 22.0};
  g.rho12 = {2.0, 3.0, 4.0};
  g.rho21 = {23.0, 24.0, 25.0};
  g.rho22 = {1.0, 2.0, 3.0};
  g.a = 0.8;
  g.a_tilde = 1.3;
  ControllerOptions c;
  c.safeguard = false;
  c.network = false;  // the ‖S‖² terms have their own test; here the linear structure
  const auto k = MakeKernelParams(p, g, c, p);
  // A(z) = −k2 z on both sides of ε: β1 = −k2, β2 = 0
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(k.pos_beta1[i], -g.lambda12[i]);
    EXPECT_EQ(k.pos_beta2[i], 0.0);
    EXPECT_EQ(k.att_beta1[i], -g.rho12[i]);
    EXPECT_EQ(k.att_beta2[i], 0.0);
  }
  const test::State x = SomeState();
  DesiredT<double> d{{0.1, 0.25, 1.0}, {0.3, -0.1, 0.2}, 0.0, {0, 0, 0}};
  test::State dx{};
  ControlOutput<double> out;
  EvaluateController<ReferenceMath>(k, x.data(), AttitudeTrig<double>(x.data() + kAtt), d, dx.data(), out);
  // position: α2 = −(λ11 + λ12) ξ1 + ẋ_d, ξ2 = v − α2, Ũ = −(λ21 + λ22) ξ2 − ξ2/(2ã) − ξ1
  double ut[3];
  for (int i = 0; i < 3; ++i) {
    const double xi1 = x[kPos + i] - d.p[i];
    const double xi2 = x[kVel + i] - (-(g.lambda11[i] + g.lambda12[i]) * xi1 + d.v[i]);
    ut[i] = -(g.lambda21[i] + g.lambda22[i]) * xi2 - xi2 / (2 * g.a_tilde) - xi1;
  }
  const double m = p.mass, gr = p.gravity;
  const double u1 = m * std::sqrt(ut[0] * ut[0] + ut[1] * ut[1] + (ut[2] + gr) * (ut[2] + gr));
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(out.u[0], u1, kTol * u1);
  EXPECT_NEAR(out.att_d[0], std::asin(-m * ut[1] / u1), kTol);
  EXPECT_NEAR(out.att_d[1], std::atan(ut[0] / (ut[2] + gr)), kTol);
  // attitude: α1 = −(ρ11 + ρ12) Z1 − Λ1⁻¹F1 + Λ1⁻¹ζ2, U_j = J_j[−(ρ21 + ρ22) z2 − z1 − z2/(2a)]
  const double phi = x[kAtt], theta = x[kAtt + 1];
  const double q = x[kRate + 1], r = x[kRate + 2];
  const double f1[3] = {std::tan(theta) * (q * std::sin(phi) + r * std::cos(phi)), -r * std::sin(phi),
                        std::sin(phi) / std::cos(theta) * q};
  const double l1inv[3] = {1.0, 1.0 / std::cos(phi), std::cos(theta) / std::cos(phi)};
  for (int j = 0; j < 3; ++j) {
    const double z1 = x[kAtt + j] - out.att_d[j];
    const double alpha1 = -(g.rho11[j] + g.rho12[j]) * z1 - l1inv[j] * f1[j] + l1inv[j] * x[kZeta2 + j];
    const double z2 = x[kRate + j] - alpha1;
    const double uj = p.inertia[j] * (-(g.rho21[j] + g.rho22[j]) * z2 - z1 - z2 / (2 * g.a));
    EXPECT_NEAR(out.u[1 + j], uj, kTol * (1 + std::fabs(uj))) << j;
  }
}

TEST(ControllerTypes, ScenarioKeysSelectTheLawAndItsGains) {
  const Scenario s = ParseScenario(
      "controller: {type: pid}\npid: {kp_pos: [1, 2, 3], ki_att: 0.5}\nse3: {kr: 2}\n", "t.yaml");
  EXPECT_EQ(s.controller.type, ControllerType::kPid);
  EXPECT_EQ(s.pid.kp_pos[1], 2.0);
  EXPECT_EQ(s.pid.ki_att[2], 0.5);  // a number is tied over the three axes
  EXPECT_EQ(s.se3.kr[0], 2.0);
  const Instance in = InstanceFromScenario(s);
  EXPECT_EQ(in.pid.kp_pos[2], 3.0);
  EXPECT_EQ(in.se3.kr[2], 2.0);
  try {
    ParseScenario("controller: {type: lqr}\n", "t.yaml");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("ftbnn, pid, se3"), std::string::npos) << e.what();
  }
  try {
    ParseScenario("pid:\n  kd_pos: -1\n", "t.yaml");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pid.kd_pos"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ftq
