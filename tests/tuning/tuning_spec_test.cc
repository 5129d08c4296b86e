// The tuning file: what it accepts, and the clear file:line messages for what it rejects.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "ftq/yaml_fields.h"
#include "../key_collector.h"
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
  EXPECT_REJECTED("parameters:\n  lambda99: {lower: 1, upper: 2}\n", "test.tuning.yaml:2: ",
                  "parameters = 'lambda99' violates a gain of the scenario's controller.type (ftbnn: "
                  "rho11, rho12,");
  EXPECT_REJECTED("parameters:\n  lambda99: {lower: 1, upper: 2}\n", "pid: kp_pos, kd_pos",
                  "one axis of a per-axis gain: rho11[0], rho11[1], rho11[2])");
  EXPECT_REJECTED("parameters:\n  rho11[3]: {lower: 1, upper: 2}\n", "test.tuning.yaml:2: ",
                  "parameters = 'rho11[3]' violates");
  EXPECT_REJECTED("parameters:\n  mu[0]: {lower: 1.01, upper: 1.2}\n", "test.tuning.yaml:2: ",
                  "parameters = 'mu[0]' violates");
}

TEST(TuningSpec, RejectsLowerAboveUpper) {
  EXPECT_EQ(ErrorOf("parameters:\n  rho11:\n    lower: 50\n    upper: 10\n"),
            "test.tuning.yaml:4: parameters.rho11.upper = 10 violates upper > lower = 50");
  // an absent bound: the line of the entry
  EXPECT_EQ(ErrorOf("parameters:\n  rho11: {lower: 5}\n"),
            "test.tuning.yaml:2: parameters.rho11.upper = (none) violates a number: lower and upper "
            "are both required");
}

TEST(TuningSpec, RuleAboutABracketedParameterPointsAtItsLine) {
  const std::string text = "parameters:\n  rho11: {lower: 1, upper: 5}\n  lambda12[2]:\n    lower: 1\n"
                           "    upper: 5\n    initial: 9\n";
  EXPECT_EQ(ErrorOf(text), "test.tuning.yaml:6: parameters.lambda12[2].initial = 9 violates "
                           "lower <= initial <= upper, [1, 5]");
  const TuningSpec s = Parse("parameters:\n  rho11: {lower: 1, upper: 5}\n  lambda12[2]: {lower: 1, upper: 5}\n");
  EXPECT_EQ(s.parameters[1].where, "test.tuning.yaml:3");
}

TEST(TuningSpec, RejectsUnknownAlgorithm) {
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: GN_ANNEALING}\n",
                  "test.tuning.yaml:5: ",
                  "algorithm.stages[0].name = 'GN_ANNEALING' violates a known NLopt algorithm (for "
                  "instance GN_DIRECT_L,");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: LN_SBPLX}\n    - "
                                            "{max_evaluations: 5}\n"),
            "test.tuning.yaml:6: algorithm.stages[1].name = '' violates a stage names its NLopt "
            "algorithm (e.g. GN_DIRECT_L, LN_BOBYQA)");
}

TEST(TuningSpec, RejectsEmptyScenarioSet) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "scenario_set:\n  trajectories: []\n"),
            "test.tuning.yaml:4: scenario_set.trajectories = [] violates a non-empty scenario set "
            "(trajectories x initial.count x plant.count = 0 x 1 x 1 = 0)");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "scenario_set:\n  seed: 2\n  plant:\n    count: 0\n"),
            "test.tuning.yaml:6: scenario_set.plant.count = 0 violates count >= 1, a non-empty scenario "
            "set (trajectories x initial.count x plant.count = 1 x 1 x 0 = 0)");
}

TEST(TuningSpec, RejectsBoundsOutsideTheGainsDomain) {
  EXPECT_EQ(ErrorOf("parameters:\n  mu: {lower: 0.9, upper: 1.5, scale: linear}\n"),
            "test.tuning.yaml:2: parameters.mu.lower = 0.9 violates a valid value of mu (gains.mu = 0.9 "
            "violates mu > 1 (or mu = nu = 1, the linear ablation))");
  EXPECT_REJECTED("parameters:\n  nu: {lower: 0.6, upper: 1.2, scale: linear}\n", "test.tuning.yaml:2: ",
                  "parameters.nu.upper = 1.2 violates a valid value of nu (gains.nu = 1.2 violates 0 < nu < 1");
  // ν = 1/μ must stay above 1/2, so μ < 2.
  EXPECT_REJECTED("ties: {nu_is_inverse_mu: true}\nparameters:\n  mu: {lower: 1.01, upper: 2.5}\n",
                  "test.tuning.yaml:3: ",
                  "parameters.mu.upper = 2.5 violates a valid value of mu with the ties applied (gains.nu = "
                  "0.4 violates nu > 0.5");
  EXPECT_EQ(ErrorOf("parameters:\n  rho11: {lower: 0, upper: 5, scale: log}\n"),
            "test.tuning.yaml:2: parameters.rho11.lower = 0 violates lower > 0 (scale: log)");
  EXPECT_EQ(ErrorOf("parameters:\n  rho11: {lower: 1, upper: 5, initial: 7}\n"),
            "test.tuning.yaml:2: parameters.rho11.initial = 7 violates lower <= initial <= upper, [1, 5]");
}

TEST(TuningSpec, RejectsConflictingParametersAndTies) {
  EXPECT_EQ(ErrorOf("parameters:\n  rho11: {lower: 1, upper: 5}\n  rho11[1]: {lower: 1, upper: 5}\n"),
            "test.tuning.yaml:3: parameters = 'rho11[1]' violates a gain free only once (it overlaps "
            "'rho11')");
  EXPECT_EQ(ErrorOf("ties: {attitude_equals_position: true}\nparameters:\n  lambda21: {lower: 1, upper: 5}\n"),
            "test.tuning.yaml:3: parameters = 'lambda21' violates a gain the ties leave free "
            "(ties.attitude_equals_position sets lambda21 from its attitude twin): free rho21 instead");
  EXPECT_REJECTED("ties: {nu_is_inverse_mu: true}\nparameters:\n  nu: {lower: 0.6, upper: 0.9}\n",
                  "test.tuning.yaml:3: ", "parameters = 'nu' violates a gain the ties leave free");
}

TEST(TuningSpec, RejectsUnusableAlgorithms) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: LD_LBFGS}\n"),
            "test.tuning.yaml:5: algorithm.stages[0].name = 'LD_LBFGS' violates a derivative-free "
            "algorithm (GN_ or LN_): the tuner provides no gradients");
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: G_MLSL_LDS}\n",
                  "test.tuning.yaml:5: algorithm.stages[0].name = 'G_MLSL_LDS' violates",
                  "need local_algorithm (e.g. LN_BOBYQA)");
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: LN_BOBYQA, local_algorithm: LN_SBPLX}\n",
                  "test.tuning.yaml:5: algorithm.stages[0].local_algorithm = 'LN_SBPLX' violates",
                  "only MLSL and AUGLAG do; name = 'LN_BOBYQA'");
  EXPECT_REJECTED(std::string(kMinimal) + "algorithm:\n  stages:\n    - {name: AUGLAG, local_algorithm: GN_ISRES}\n",
                  "test.tuning.yaml:5: algorithm.stages[0].local_algorithm = 'GN_ISRES' violates",
                  "a local LN_ algorithm");
  // DIRECT-L has no inequality constraints; COBYLA has.
  const std::string constrained = std::string(kMinimal) + "constraint: {t_max: 100, method: nlopt}\n";
  EXPECT_REJECTED(constrained + "algorithm:\n  stages:\n    - {name: GN_DIRECT_L}\n",
                  "test.tuning.yaml:6: algorithm.stages[0].name = 'GN_DIRECT_L' violates",
                  "an algorithm that accepts inequality constraints");
  EXPECT_EQ(ErrorOf(constrained + "algorithm:\n  stages:\n    - {name: LN_COBYLA}\n"), "");
  // the default stages too (GN_DIRECT_L first): no line to point at, the file
  EXPECT_REJECTED(constrained, "test.tuning.yaml: algorithm.stages[0].name = 'GN_DIRECT_L' violates",
                  "inequality constraints");
}

TEST(TuningSpec, RejectsUnknownKeysMetricsAndValues) {
  EXPECT_REJECTED(std::string(kMinimal) + "cost:\n  weights: {ise_pos: 1}\n", "test.tuning.yaml:4: ",
                  "cost.weights = 'ise_pos' violates a metric name (known: rms_position_error,");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "cost:\n  weights: {ise_position: 0}\n"),
            "test.tuning.yaml:4: cost.weights = all 0 violates at least one weight > 0 (the cost would be 0)");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "cost:\n  weights: {ise_position: -1}\n"),
            "test.tuning.yaml:4: cost.weights.ise_position = -1 violates weight >= 0");
  EXPECT_REJECTED(std::string(kMinimal) + "refine: {enable: true}\n", "test.tuning.yaml:3: ",
                  "unknown key 'refine.enable'");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "constraint: {t_max: -5}\n"),
            "test.tuning.yaml:3: constraint.t_max = -5 violates t_max > 0 [s] (or 'none')");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "constraint: {t_max: soon}\n"),
            "test.tuning.yaml:3: constraint.t_max = 'soon' violates constraint.t_max is a number");
  EXPECT_REJECTED(std::string(kMinimal) + "constraint: {t_max: 60, bound: loose}\n", "test.tuning.yaml:3: ",
                  "violates constraint.bound is one of printed, corrected, tight");
  EXPECT_REJECTED(std::string(kMinimal) + "scenario_set:\n  trajectories: [{type: spiral}]\n",
                  "test.tuning.yaml:4: ", "is one of paper, setpoint, helix, figure_eight");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "scenario_set:\n  trajectories: [{type: setpoint}, {radius: -1}]\n"),
            "test.tuning.yaml:4: scenario_set.trajectories[1].radius = -1 violates radius > 0");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "scenario_set:\n  plant: {mass: 1.5}\n"),
            "test.tuning.yaml:4: scenario_set.plant.mass = 1.5 violates 0 <= relative half-width < 1");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "refine: {step: 0.5}\n"),
            "test.tuning.yaml:3: refine.step = 0.5 violates 0 < step <= 0.25 (unit coordinates)");
  EXPECT_EQ(ErrorOf("parameters: {}\n"),
            "test.tuning.yaml:1: parameters = (none) violates at least one free gain: a mapping of gain "
            "name -> {lower, upper, scale}");
  EXPECT_REJECTED("cost: {}\n", "test.tuning.yaml: parameters = (none) violates", "at least one free gain");
}

TEST(TuningSpec, OverridesApplyAndArePointedAt) {
  const TuningSpec s =
      ParseTuning(std::string(kMinimal) + "constraint: {t_max: 100}\n", "f.yaml", {"constraint.t_max=none"});
  EXPECT_FALSE(s.constraint.bound_s.has_value());
  const std::string msg = ErrorOf(kMinimal, {"algorithm.seed=-1"});
  EXPECT_NE(msg.find("--tuning-set algorithm.seed"), std::string::npos) << msg;
}

// One bad value, one message: "key = value violates rule", after "FILE:LINE: " when the file gives
// it and after "--tuning-set key: " when the command line does (issue 9, item 4).
TEST(TuningSpec, ABadValueReadsTheSameFromTheFileAndFromTuningSet) {
  const std::string rule = "cost.divergence_penalty = -1 violates divergence_penalty > 0 (finite)";
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "cost:\n  divergence_penalty: -1\n"), "test.tuning.yaml:4: " + rule);
  EXPECT_EQ(ErrorOf(kMinimal, {"cost.divergence_penalty=-1"}), "--tuning-set cost.divergence_penalty: " + rule);
  // an override on top of a good file value wins, and is what the message names
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "cost:\n  divergence_penalty: 5\n", {"cost.divergence_penalty=-1"}),
            "--tuning-set cost.divergence_penalty: " + rule);
  // a rule inside a parameter, and a type error, the same way
  const std::string bounds = "parameters.rho11.upper = 10 violates upper > lower = 50";
  EXPECT_EQ(ErrorOf("parameters:\n  rho11: {lower: 50, upper: 10}\n"), "test.tuning.yaml:2: " + bounds);
  EXPECT_EQ(ErrorOf("parameters:\n  rho11: {lower: 50, upper: 100}\n", {"parameters.rho11.upper=10"}),
            "--tuning-set parameters.rho11.upper: " + bounds);
  const std::string type = "scenario_set.initial.count = 'many' violates scenario_set.initial.count is a whole number";
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "scenario_set: {initial: {count: many}}\n"), "test.tuning.yaml:3: " + type);
  EXPECT_EQ(ErrorOf(kMinimal, {"scenario_set.initial.count=many"}), "--tuning-set scenario_set.initial.count: " + type);
}

}  // namespace
}  // namespace ftq::tuning

namespace ftq::testing {  // beside KeyCollector, for argument-dependent lookup from VisitTuning
// The three keys that the reader and the JSON writer visit with their own overloads.
void ParametersField(KeyCollector& c, std::vector<tuning::ParameterSpec>&) { c.keys.push_back("parameters"); }
void TrajectoriesField(KeyCollector& c, std::optional<std::vector<TrajectorySpec>>&) {
  c.keys.push_back(c.prefix + "trajectories");
}
void TmaxField(KeyCollector& c, std::optional<double>&) { c.keys.push_back(c.prefix + "t_max"); }
}  // namespace ftq::testing

namespace ftq::tuning {
namespace {

using ftq::testing::KeyCollector;

TEST(TuningReference, DocumentsEveryKeyOfTheFieldList) {
  std::ifstream in(FTQ_DOCS_DIR "/tuning-reference.md");
  ASSERT_TRUE(in) << "docs/tuning-reference.md";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TuningSpec spec;
  KeyCollector collector;
  VisitTuning(collector, spec);
  ASSERT_GT(collector.keys.size(), 40u);
  for (const std::string& full : collector.keys) {
    // the key's last part in backticks, alone or after a dot: `seed`, `initial.count`, `.velocity`
    const std::string leaf = full.substr(full.rfind('.') == std::string::npos ? 0 : full.rfind('.') + 1);
    const bool alone = doc.find("`" + leaf + "`") != std::string::npos;
    EXPECT_TRUE(alone || doc.find("." + leaf + "`") != std::string::npos) << "undocumented key " << full;
  }
}

}  // namespace
}  // namespace ftq::tuning
