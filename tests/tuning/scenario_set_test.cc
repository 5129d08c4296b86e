// The scenario set: its size and order, the nominal sample, replay from (seed, index), ranges.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/simulate.h"
#include "ftq/tuning/scenario_set.h"
#include "ftq/yaml_fields.h"
#include "test_util.h"

namespace ftq::tuning {
namespace {

using testing::Parse;

constexpr const char* kSet = R"(
parameters: {rho11: {lower: 1, upper: 100}}
scenario_set:
  seed: 5
  trajectories: [{type: setpoint, position: [1, 0, 1]}, {type: helix}]
  initial: {count: 3, position: [0.2, 0.3, 0.4], attitude: [0.05, 0.05, 0.1]}
  plant: {count: 4, mass: 0.1, inertia: [0.2, 0.2, 0.1], wind_force: [0.3, 0.3, 0]}
)";

TEST(ScenarioSet, IsTrajectoriesTimesInitialTimesPlantInNestingOrder) {
  const TuningSpec spec = Parse(kSet);
  const Scenario base = testing::ShortScenario();
  const ScenarioSet set = BuildScenarioSet(base, spec.scenario_set);
  ASSERT_EQ(set.instances.size(), 2u * 3u * 4u);
  EXPECT_EQ(set.trajectories.size(), 2u);
  EXPECT_EQ(set.instances[0].trajectory, 0);
  EXPECT_EQ(set.instances[12].trajectory, 1);
  EXPECT_EQ(set.labels[13], "trajectory 1, initial 0, plant 1");
  // Sample 0 is the scenario itself and keeps no separate controller model.
  EXPECT_EQ(set.instances[0].initial.position, base.initial.position);
  EXPECT_EQ(set.instances[0].plant.mass, base.plant.mass);
  EXPECT_FALSE(set.instances[0].controller_model.has_value());
  // A perturbed plant is the truth model; the controller keeps the nominal one.
  const Instance& perturbed = set.instances[1];
  EXPECT_NE(perturbed.plant.mass, base.plant.mass);
  ASSERT_TRUE(perturbed.controller_model.has_value());
  EXPECT_EQ(perturbed.controller_model->mass, base.plant.mass);
  // The same initial sample for every plant sample of it.
  EXPECT_EQ(set.instances[4].initial.position, set.instances[7].initial.position);
  EXPECT_NE(set.instances[4].initial.position, set.instances[0].initial.position);
}

// The set flies the scenario's random disturbances (gusts, torques, measurement noise), each
// instance on its own stream (its index): the tuner tunes what `ftquad simulate best.yaml` flies.
TEST(ScenarioSet, FliesTheScenariosDisturbancesOneStreamPerInstance) {
  const TuningSpec spec = Parse("parameters: {rho11: {lower: 1, upper: 100}}\n"
                                "scenario_set: {initial: {count: 2, position: 0.1}, plant: {count: 2, mass: 0.1}}\n");
  Scenario base = testing::ShortScenario(0.5);
  base.disturbances.gust_sigma = {0.3, 0.3, 0.1};
  base.disturbances.noise_attitude = {0.002, 0.002, 0.002};
  const ScenarioSet set = BuildScenarioSet(base, spec.scenario_set);
  for (size_t k = 0; k < set.instances.size(); ++k) {
    EXPECT_EQ(set.instances[k].disturbances.gust_sigma, base.disturbances.gust_sigma);
    EXPECT_EQ(set.instances[k].noise_stream, k);
  }
  // Instance 0 is the scenario itself: the same flight, bit for bit, as the scenario alone.
  BatchProblem one = ProblemFromScenario(base, false);
  BatchProblem first;
  first.simulation = set.simulation;
  first.trajectories = set.trajectories;
  first.instances = {set.instances[0]};
  const BatchResult a = SimulateBatch(one), b = SimulateBatch(first);
  EXPECT_EQ(a.instances[0].metrics.ise_position, b.instances[0].metrics.ise_position);
  // ... and the noise is there: without it the flight differs.
  base.disturbances = {};
  const BatchResult quiet = SimulateBatch(ProblemFromScenario(base, false));
  EXPECT_NE(quiet.instances[0].metrics.ise_position, b.instances[0].metrics.ise_position);
}

TEST(ScenarioSet, SamplesStayInTheirRanges) {
  const TuningSpec spec = Parse(kSet);
  const Scenario base = testing::ShortScenario();
  const InitialPerturbation& ip = spec.scenario_set.initial;
  const PlantPerturbation& pp = spec.scenario_set.plant;
  for (int k = 1; k < 200; ++k) {
    const InitialState s = SampleInitial(base.initial, ip, 5, k);
    const PlantParams p = SamplePlant(base.plant, pp, 5, k);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::fabs(s.position[i] - base.initial.position[i]), ip.position[i]);
      EXPECT_LE(std::fabs(s.attitude[i] - base.initial.attitude[i]), ip.attitude[i]);
      EXPECT_LE(std::fabs(p.inertia[i] / base.plant.inertia[i] - 1.0), pp.inertia[i] + 1e-15);
      EXPECT_LE(std::fabs(p.wind_force[i] - base.plant.wind_force[i]), pp.wind_force[i]);
    }
    EXPECT_LE(std::fabs(p.mass / base.plant.mass - 1.0), pp.mass + 1e-15);
    EXPECT_EQ(s.velocity, base.initial.velocity);  // half-width 0: untouched
  }
}

TEST(ScenarioSet, EverySampleReplaysFromSeedAndIndexAlone) {
  const TuningSpec spec = Parse(kSet);
  const Scenario base = testing::ShortScenario();
  const ScenarioSet a = BuildScenarioSet(base, spec.scenario_set);
  // Sample (initial 2, plant 3) rebuilt on its own equals its place in the set.
  const InitialState s = SampleInitial(base.initial, spec.scenario_set.initial, 5, 2);
  const PlantParams p = SamplePlant(base.plant, spec.scenario_set.plant, 5, 3);
  const Instance& in = a.instances[2 * 4 + 3];
  EXPECT_EQ(in.initial.position, s.position);
  EXPECT_EQ(in.initial.attitude, s.attitude);
  EXPECT_EQ(in.plant.mass, p.mass);
  EXPECT_EQ(in.plant.inertia, p.inertia);
  // Another seed draws other samples; include_nominal: false perturbs sample 0 too.
  TuningSpec other = spec;
  other.scenario_set.seed = 6;
  other.scenario_set.plant.include_nominal = false;
  const ScenarioSet b = BuildScenarioSet(base, other.scenario_set);
  EXPECT_NE(b.instances[5].initial.position, a.instances[5].initial.position);
  EXPECT_NE(b.instances[0].plant.mass, base.plant.mass);
}

TEST(ScenarioSet, RejectsASampleThatIsNotAValidScenario) {
  TuningSpec spec = Parse(kSet);
  spec.scenario_set.initial.attitude = {3.0, 3.0, 0.0};  // roll and pitch beyond the limit
  try {
    BuildScenarioSet(testing::ShortScenario(), spec.scenario_set);
    FAIL() << "a roll beyond the divergence angle accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenario_set: scenario_set.initial.attitude = sample (trajectory 0, "
                                          "initial 1, plant 0) with roll = ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(" violates |roll|, |pitch| < simulation.divergence_angle_deg = 89 deg"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ftq::tuning
