// The tuning file: what it accepts, and the clear file:line messages for what it rejects.
#include <gtest/gtest.h>

#include "ftq/yaml_fields.h"
#include "test_util.h"

namespace ftq::tuning {
namespace {

using testing::Parse;

/// The message of the ConfigError that parsing `text` throws ("" when it does not throw).
std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParseTuning(text, "test.tuning.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REJECTED(text, where, fragment)               \
  do {                                                       \
    const std::string msg = ErrorOf(text);                   \
    EXPECT_NE(msg.find(where), std::string::npos) << msg;    \
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg; \
  } while (0)

constexpr const char* kMinimal = "parameters:\n  lambda11: {lower: 1, upper: 100}\n";

TEST(TuningSpec, MinimalFileTakesTheDocumentedDefaults) {
  const TuningSpec s = Parse(kMinimal);
  ASSERT_EQ(s.parameters.size(), 1u);
  EXPECT_EQ(s.parameters[0].name, "lambda11");
  EXPECT_EQ(s.parameters[0].scale, Scale::kLog);
  EXPECT_FALSE(s.parameters[0].initial.has_value());
  EXPECT_EQ(s.parameters[0].where, "test.tuning.yaml:2");
  ASSERT_EQ(s.cost.weights.size(), 1u);
  EXPECT_EQ(s.cost.weights[0].first, "ise_position");
  EXPECT_EQ(s.scenario_set.size(), 1);
  EXPECT_FALSE(s.constraint.bound_s.has_value());
  ASSERT_EQ(s.algorithm.stages.size(), 2u);
  EXPECT_EQ(s.algorithm.stages[0].algorithm, "GN_DIRECT_L");
  EXPECT_EQ(s.algorithm.stages[1].algorithm, "LN_BOBYQA");
  EXPECT_FALSE(s.refine.enabled);
}

TEST(TuningSpec, FullFileReadsEverySection) {
  const TuningSpec s = Parse(R"(
parameters:
  rho11: {lower: 1, upper: 100, scale: log, initial: 21}
  lambda12[2]: {lower: 0.5, upper: 5, scale: linear}
  mu: {lower: 1.001, upper: 1.5, scale: linear}
ties: {nu_is_inverse_mu: true}
cost:
  weights: {ise_position: 1, control_effort_torque: 0.01}
  divergence_penalty: 500
scenario_set:
  seed: 7
  trajectories: [{type: setpoint, position: [1, 0, 1]}, {type: helix, radius: 2}]
  initial: {count: 3, position: [0.1, 0.1, 0.2]}
  plant: {count: 2, mass: 0.1, inertia: [0.1, 0.1, 0.05], wind_force: 0.2}
constraint: {t_max: 200, subsystem: attitude, eta: 0.4, bound: tight, method: nlopt}
algorithm:
  seed: 3
  stages:
    - {name: GN_ISRES, max_evaluations: 50, population: 20}
    - {name: nlopt_ln_cobyla, max_evaluations: 30, initial_step: 0.05, xtol_rel: 1e-4}
refine: {enabled: true, max_iterations: 4, step: 0.002, sample_interval_s: 0.1}
)");
  ASSERT_EQ(s.parameters.size(), 3u);
  EXPECT_EQ(*s.parameters[0].initial, 21.0);
  EXPECT_EQ(s.parameters[1].scale, Scale::kLinear);
  EXPECT_TRUE(s.ties.nu_is_inverse_mu);
  EXPECT_EQ(s.cost.divergence_penalty, 500.0);
  EXPECT_EQ(s.scenario_set.seed, 7u);
  EXPECT_EQ(s.scenario_set.size(), 2 * 3 * 2);
  EXPECT_EQ(s.scenario_set.trajectories->at(1).type, TrajectoryType::kHelix);
  EXPECT_EQ(s.scenario_set.plant.wind_force[2], 0.2);
  EXPECT_EQ(*s.constraint.bound_s, 200.0);
  EXPECT_EQ(s.constraint.subsystem, TmaxSubsystem::kAttitude);
  EXPECT_EQ(s.constraint.method, ConstraintMethod::kNlopt);
  EXPECT_EQ(s.constraint.bound, BoundKind::kTight);
  EXPECT_EQ(s.algorithm.seed, 3u);
  EXPECT_EQ(s.algorithm.stages[1].algorithm, "nlopt_ln_cobyla");
  EXPECT_EQ(s.algorithm.stages[1].initial_step, 0.05);
  EXPECT_EQ(s.refine.max_iterations, 4);
  // The canonical JSON carries every key.
  const nlohmann::json j = TuningToJson(s);
  EXPECT_EQ(j["parameters"][1]["name"], "lambda12[2]");
  EXPECT_EQ(j["constraint"]["t_max"], 200.0);
  EXPECT_EQ(j["constraint"]["bound"], "tight");
  EXPECT_EQ(j["algorithm"]["stages"][0]["population"], 20);
}

TEST(TuningSpec, AlgorithmNamesAreNloptsWithOrWithoutPrefix) {
  EXPECT_GE(AlgorithmFromName("GN_DIRECT_L"), 0);
  EXPECT_EQ(AlgorithmFromName("gn_direct_l"), AlgorithmFromName("NLOPT_GN_DIRECT_L"));
  EXPECT_LT(AlgorithmFromName("GN_SIMULATED_ANNEALING"), 0);
  EXPECT_LT(AlgorithmFromName(""), 0);
}

TEST(TuningSpec, RejectsUnknownParameter) {
  EXPECT_REJECTED("parameters:\n  lambda99: {lower: 1, upper: 2}\n", "test.tuning.yaml:2",
                  "unknown parameter 'lambda99'");
  EXPECT_REJECTED("parameters:\n  rho11[3]: {lower: 1, upper: 2}\n", "test.tuning.yaml:2",
                  "unknown parameter 'rho11[3]'");
  EXPECT_REJECTED("parameters:\n  mu[0]: {lower: 1.01, upper: 1.2}\n", "test.tuning.yaml:2",
                  "unknown parameter 'mu[0]'");
}

TEST(TuningSpec, RejectsLowerAboveUpper) {
  EXPECT_REJECTED("parameters:\n  rho11:\n    lower: 50\n    upper: 10\n", "test.tuning.yaml:4",
                  "lower = 50, upper = 10: need lower < upper");
}

TEST(TuningSpec, RejectsUnknownAlgorithm) {
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: GN_ANNEALING}\n",
                  "test.tuning.yaml:5", "'GN_ANNEALING': unknown NLopt algorithm");
}

TEST(TuningSpec, RejectsEmptyScenarioSet) {
  EXPECT_REJECTED(std::string(kMinimal) + "scenario_set:\n  trajectories: []\n", "test.tuning.yaml:4",
                  "empty scenario set (trajectories x initial.count x plant.count = 0 x 1 x 1 = 0)");
  EXPECT_REJECTED(std::string(kMinimal) + "scenario_set:\n  seed: 2\n  plant:\n    count: 0\n",
                  "test.tuning.yaml:6", "empty scenario set");
}

TEST(TuningSpec, RejectsBoundsOutsideTheGainsDomain) {
  EXPECT_REJECTED("parameters:\n  mu: {lower: 0.9, upper: 1.5, scale: linear}\n", "test.tuning.yaml:2",
                  "mu > 1");
  EXPECT_REJECTED("parameters:\n  nu: {lower: 0.6, upper: 1.2, scale: linear}\n", "test.tuning.yaml:2",
                  "0 < nu < 1");
  // ν = 1/μ must stay above 1/2, so μ < 2.
  EXPECT_REJECTED("ties: {nu_is_inverse_mu: true}\nparameters:\n  mu: {lower: 1.01, upper: 2.5}\n",
                  "test.tuning.yaml:3", "nu > 0.5");
  EXPECT_REJECTED("parameters:\n  rho11: {lower: 0, upper: 5, scale: log}\n", "test.tuning.yaml:2",
                  "lower > 0 (scale: log)");
  EXPECT_REJECTED("parameters:\n  rho11: {lower: 1, upper: 5, initial: 7}\n", "test.tuning.yaml:2",
                  "initial = 7 lies outside [1, 5]");
}

TEST(TuningSpec, RejectsConflictingParametersAndTies) {
  EXPECT_REJECTED("parameters:\n  rho11: {lower: 1, upper: 5}\n  rho11[1]: {lower: 1, upper: 5}\n",
                  "test.tuning.yaml:3", "overlaps parameters.rho11");
  EXPECT_REJECTED("ties: {attitude_equals_position: true}\nparameters:\n  lambda21: {lower: 1, upper: 5}\n",
                  "test.tuning.yaml:3", "free rho21 instead");
  EXPECT_REJECTED("ties: {nu_is_inverse_mu: true}\nparameters:\n  nu: {lower: 0.6, upper: 0.9}\n",
                  "test.tuning.yaml:3", "free mu instead");
}

TEST(TuningSpec, RejectsUnusableAlgorithms) {
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: LD_LBFGS}\n",
                  "test.tuning.yaml:5", "needs gradients");
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: G_MLSL_LDS}\n",
                  "test.tuning.yaml:5", "needs local_algorithm");
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: LN_BOBYQA, local_algorithm: LN_SBPLX}\n",
                  "test.tuning.yaml:5", "takes no sub-algorithm");
  // DIRECT-L has no inequality constraints; COBYLA has.
  const std::string constrained = std::string(kMinimal) + "constraint: {t_max: 100, method: nlopt}\n";
  EXPECT_REJECTED(constrained + "algorithm:\n  stages:\n    - {name: GN_DIRECT_L}\n", "test.tuning.yaml:6",
                  "does not accept inequality constraints");
  EXPECT_EQ(ErrorOf(constrained + "algorithm:\n  stages:\n    - {name: LN_COBYLA}\n"), "");
}

TEST(TuningSpec, RejectsUnknownKeysMetricsAndValues) {
  EXPECT_REJECTED(std::string(kMinimal) + "cost:\n  weights: {ise_pos: 1}\n", "test.tuning.yaml:4",
                  "unknown metric 'ise_pos'");
  EXPECT_REJECTED(std::string(kMinimal) + "cost:\n  weights: {ise_position: 0}\n", "test.tuning.yaml:4",
                  "every weight is 0");
  EXPECT_REJECTED(std::string(kMinimal) + "refine: {enable: true}\n", "test.tuning.yaml:3",
                  "unknown key 'refine.enable'");
  EXPECT_REJECTED(std::string(kMinimal) + "constraint: {t_max: -5}\n", "test.tuning.yaml:3",
                  "t_max > 0");
  EXPECT_REJECTED(std::string(kMinimal) + "constraint: {t_max: 60, bound: loose}\n", "test.tuning.yaml:3",
                  "violates constraint.bound is one of printed, corrected, tight");
  EXPECT_REJECTED(std::string(kMinimal) + "scenario_set:\n  trajectories: [{type: spiral}]\n",
                  "test.tuning.yaml:4", "is one of paper, setpoint, helix, figure_eight");
  EXPECT_REJECTED("parameters: {}\n", "test.tuning.yaml:1", "non-empty mapping");
  EXPECT_REJECTED("cost: {}\n", "test.tuning.yaml", "parameters: missing");
}

TEST(TuningSpec, OverridesApplyAndArePointedAt) {
  const TuningSpec s =
      ParseTuning(std::string(kMinimal) + "constraint: {t_max: 100}\n", "f.yaml", {"constraint.t_max=none"});
  EXPECT_FALSE(s.constraint.bound_s.has_value());
  const std::string msg = ErrorOf(kMinimal, {"algorithm.seed=-1"});
  EXPECT_NE(msg.find("--tuning-set algorithm.seed"), std::string::npos) << msg;
}

}  // namespace
}  // namespace ftq::tuning
