// Study files: every key read, canonical draw order, and bad input rejected with file:line, key,
// value and reason.
#include <gtest/gtest.h>

#include <optional>

#include "ftq/metric_table.h"
#include "ftq/verify/sampler.h"
#include "ftq/verify/study.h"
#include "ftq/scenario_io.h"
#include "ftq/yaml_fields.h"

namespace ftq::robustness {
namespace {

/// The message ParseStudy throws for `text` (file name "bad.yaml"), or "" if it parsed.
std::string ErrorOf(const std::string& text) {
  try {
    ParseStudy(text, "bad.yaml", DefaultScenario());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyFile, EmptyFileHasNoUncertaintyAndTheScenarioPlant) {
  const Study st = ParseStudy("", "empty.yaml", DefaultScenario());
  EXPECT_TRUE(st.uncertain.empty());
  EXPECT_EQ(st.plant.mass, DefaultScenario().plant.mass);
  EXPECT_EQ(st.controller_model, ControllerModel::kNominal);
  EXPECT_EQ(std::string(MetricTable()[st.worst_metric].name), "max_position_error");
}

TEST(StudyFile, ReadsEveryKey) {
  const std::string text = R"(name: full
samples: 123
seed: 77
controller_model: truth
chunk_size: 64
uncertain:
  mass: {distribution: uniform, relative: 0.2}
  inertia: {distribution: normal, relative: [0.1, 0.1, 0.05], truncate: 2.5}
  drag_coefficient: {relative: 0.5}
  wind_force: {distribution: normal, absolute: 0.3, per_axis: false}
  max_rotor_speed: {absolute: 20}
plant:
  actuator_limits: true
  max_rotor_speed: 350
disturbances:
  gust_sigma: [0.1, 0.1, 0.05]
  noise_attitude: 0.001
success:
  max_position_error: 2.5
  attitude_settled: true
settling: {position: 0.1, attitude: 0.05}
worst: {count: 4, metric: rms_position_error}
)";
  const Study st = ParseStudy(text, "full.yaml", DefaultScenario());
  EXPECT_EQ(st.name, "full");
  EXPECT_EQ(st.samples, 123);
  EXPECT_EQ(st.seed, 77u);
  EXPECT_EQ(st.controller_model, ControllerModel::kTruth);
  EXPECT_EQ(st.chunk_size, 64);
  ASSERT_EQ(st.uncertain.size(), 5u);
  EXPECT_EQ(st.uncertain[0].field, UncertainField::kMass);
  EXPECT_EQ(st.uncertain[1].field, UncertainField::kInertia);
  EXPECT_EQ(st.uncertain[1].distribution, Distribution::kNormal);
  EXPECT_EQ(st.uncertain[1].spread[2], 0.05);
  EXPECT_EQ(st.uncertain[1].truncate, 2.5);
  EXPECT_EQ(st.uncertain[2].field, UncertainField::kDragCoefficient);
  EXPECT_EQ(st.uncertain[2].distribution, Distribution::kUniform);
  EXPECT_EQ(st.uncertain[3].field, UncertainField::kMaxRotorSpeed);
  EXPECT_FALSE(st.uncertain[3].relative);
  EXPECT_EQ(st.uncertain[4].field, UncertainField::kWindForce);
  EXPECT_FALSE(st.uncertain[4].per_axis);
  EXPECT_EQ(st.uncertain[4].draws(), 1);
  EXPECT_EQ(st.uncertain[0].where, "full.yaml:7");
  EXPECT_TRUE(st.plant.actuator_limits);
  EXPECT_EQ(st.plant.max_rotor_speed, 350.0);
  EXPECT_EQ(st.disturbances.gust_sigma[2], 0.05);
  EXPECT_EQ(st.disturbances.noise_attitude[1], 0.001);
  for (int k = 0; k < kMetricCount; ++k) {
    EXPECT_EQ(st.success.bounds[k].has_value(), k == MetricIndex("max_position_error")) << k;
  }
  EXPECT_EQ(st.success.bounds[MetricIndex("max_position_error")], 2.5);
  EXPECT_TRUE(st.success.attitude_settled);
  EXPECT_FALSE(st.success.position_settled);
  EXPECT_EQ(st.settling.position, 0.1);
  EXPECT_EQ(st.worst_count, 4);
  EXPECT_EQ(st.worst_metric, MetricIndex("rms_position_error"));

  // columns: mass, inertia_x/y/z, drag, max_rotor_speed, wind_force (one common draw)
  const Sampler s(DefaultScenario(), st);
  std::vector<std::string> names;
  for (const auto& c : s.columns()) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"mass", "inertia_x", "inertia_y", "inertia_z",
                                             "drag_coefficient", "max_rotor_speed", "wind_force"}));
  EXPECT_EQ(s.columns()[5].nominal, 350.0);  // the study's plant section is the nominal truth
}

TEST(StudyFile, DrawOrderIsCanonicalNotFileOrder) {
  const Study a = ParseStudy("uncertain:\n  mass: {relative: 0.2}\n  drag_coefficient: {relative: 0.5}\n",
                             "a.yaml", DefaultScenario());
  const Study b = ParseStudy("uncertain:\n  drag_coefficient: {relative: 0.5}\n  mass: {relative: 0.2}\n",
                             "b.yaml", DefaultScenario());
  const Sampler sa(DefaultScenario(), a), sb(DefaultScenario(), b);
  for (std::uint64_t i = 0; i < 5; ++i) EXPECT_EQ(sa.Draw(i), sb.Draw(i));
}

struct BadCase {
  const char* text;
  std::vector<std::string> expected_parts;  ///< every one must appear in the message
};

TEST(StudyFile, BadInputNamesFileLineKeyValueAndReason) {
  const BadCase cases[] = {
      {"samplez: 3\n", {"bad.yaml:1", "unknown key 'samplez'", "samples"}},
      {"samples: 0\n", {"bad.yaml:1: samples = 0 violates samples >= 1"}},
      {"samples: 1000000000000\n",
       {"bad.yaml:1: samples = 1000000000000 violates samples <= ", "FTQ_MAX_SAMPLES"}},
      {"seed: -4\n", {"bad.yaml:1: seed = -4 violates seed >= 0"}},
      {"chunk_size: 1.5\n", {"bad.yaml:1: chunk_size = '1.5' violates chunk_size is a whole number"}},
      {"chunk_size: 0\n", {"bad.yaml:1: chunk_size = 0 violates chunk_size >= 1"}},
      {"controller_model: perfect\n", {"bad.yaml:1", "'perfect'", "nominal, truth"}},
      {"uncertain:\n  weight: {relative: 0.1}\n",
       {"bad.yaml:2", "uncertain.weight", "unknown key", "mass"}},
      {"uncertain:\n  mass: 0.1\n", {"bad.yaml:2", "uncertain.mass", "mapping"}},
      {"uncertain:\n  mass: {distribution: uniform}\n",
       {"bad.yaml:2: uncertain.mass = (no spread) violates", "relative", "absolute (in kg)"}},
      {"uncertain:\n  mass: {relative: 0.1, absolute: 0.05}\n",
       {"bad.yaml:2: uncertain.mass.absolute = 0.05 violates exactly one of relative, absolute"}},
      {"uncertain:\n  mass: {distribution: gaussian, relative: 0.1}\n",
       {"bad.yaml:2", "uncertain.mass.distribution", "'gaussian'", "uniform, normal"}},
      {"uncertain:\n  mass:\n    relative: -0.1\n",
       {"bad.yaml:3: uncertain.mass.relative = -0.1 violates relative >= 0"}},
      {"uncertain:\n  mass: {relative: [0.1, 0.1, 0.1]}\n",
       {"bad.yaml:2", "uncertain.mass.relative = a list of 3 violates", "is a number"}},
      {"uncertain:\n  mass: {relative: 1.0}\n",
       {"bad.yaml:2: uncertain.mass.relative = 1 violates relative < 1", "mass <= 0"}},
      {"uncertain:\n  mass: {distribution: normal, relative: 0.4}\n",
       {"bad.yaml:2: uncertain.mass.relative = 0.4 violates 3 x relative < 1",
        "a draw of -1.2 would make mass <= 0"}},
      {"uncertain:\n  mass: {relative: 0.1, truncate: 2}\n",
       {"bad.yaml:2: uncertain.mass.truncate = 2 violates", "normal only"}},
      {"uncertain:\n  mass: {distribution: normal, relative: 0.1, truncate: 0}\n",
       {"bad.yaml:2: uncertain.mass.truncate = 0 violates truncate > 0"}},
      {"uncertain:\n  mass: {relative: 0.1, per_axis: true}\n",
       {"bad.yaml:2", "unknown key 'uncertain.mass.per_axis'"}},
      {"uncertain:\n  wind_force: {relative: 0.1}\n",
       {"bad.yaml:2: uncertain.wind_force.relative[0] = 0.1 violates", "nominal wind_force is 0",
        "absolute"}},
      {"uncertain:\n  drag_coefficient: {absolute: 0.001}\n",
       {"bad.yaml:2: uncertain.drag_coefficient.absolute = 0.001 violates", "drag_coefficient < 0"}},
      {"uncertain:\n  inertia:\n    relative: [0.1, 0.1, 0.1]\n    absolute: [0, 0, 1.0e-6]\n",
       {"bad.yaml:4: uncertain.inertia.absolute = [0, 0, 1e-06] violates exactly one"}},
      {"uncertain:\n  inertia: {relative: [0.1, 0.2, 0.1], per_axis: false}\n",
       {"bad.yaml:2: uncertain.inertia.relative = [0.1, 0.2, 0.1] violates one spread"}},
      {"uncertain:\n  inertia:\n    relative: [0.1, 0.2, 1.5]\n",
       {"bad.yaml:3: uncertain.inertia.relative[2] = 1.5 violates relative < 1"}},
      {"uncertain:\n  inertia: {relative: [0.1, 0.2]}\n",
       {"bad.yaml:2", "uncertain.inertia.relative", "list of 3"}},
      {"plant:\n  mass: -1\n", {"bad.yaml:2", "plant.mass", "-1", "mass > 0"}},
      {"plant:\n  masss: 1\n", {"bad.yaml:2", "unknown key 'plant.masss'"}},
      {"disturbances:\n  seed: 3\n", {"bad.yaml:2: disturbances.seed = '3' violates", "--seed"}},
      {"disturbances:\n  gust_sigma: [0.1, -0.1, 0]\n",
       {"bad.yaml:2", "disturbances.gust_sigma", "-0.1", ">= 0"}},
      {"success:\n  max_position: 3\n", {"bad.yaml:2", "unknown key 'success.max_position'",
                                         "max_position_error"}},
      {"success:\n  max_position_error: big\n",
       {"bad.yaml:2: success.max_position_error = 'big' violates", "is a number"}},
      {"success:\n  max_position_error: .inf\n",
       {"bad.yaml:2: success.max_position_error = inf violates a finite bound"}},
      {"settling:\n  position: 0\n", {"bad.yaml:2: settling.position = 0 violates settling.position > 0"}},
      {"settling:\n  attitude: -1\n", {"bad.yaml:2: settling.attitude = -1 violates settling.attitude > 0"}},
      {"worst:\n  metric: speed\n", {"bad.yaml:2", "worst.metric", "'speed'", "rms_position_error"}},
      {"worst:\n  count: -1\n", {"bad.yaml:2: worst.count = -1 violates 0 <= worst.count <= 1000"}},
      {"name:\n", {"bad.yaml:1", "name has no value"}},
      {"uncertain: [mass]\n", {"bad.yaml:1", "uncertain", "mapping"}},
      {"uncertain:\n  mass: {relative: 0.1\n", {"bad.yaml", "YAML syntax error"}},
  };
  for (const BadCase& c : cases) {
    const std::string msg = ErrorOf(c.text);
    ASSERT_FALSE(msg.empty()) << "accepted:\n" << c.text;
    for (const std::string& part : c.expected_parts) {
      EXPECT_NE(msg.find(part), std::string::npos)
          << "message '" << msg << "' lacks '" << part << "' for:\n" << c.text;
    }
  }
}

// issue 9: a value given on the command line is checked by the same rule as in the file, and the
// message differs only in where: the file's line, or the flag the user typed.
TEST(StudyFile, ABadValueReadsTheSameFromTheFileAndFromItsFlag) {
  struct Case {
    const char* file_text;
    std::optional<long long> samples, seed;
    const char* flag;
    const char* body;
  };
  const Case cases[] = {
      {"samples: 0\n", 0, std::nullopt, "--samples", "samples = 0 violates samples >= 1"},
      {"seed: -1\n", std::nullopt, -1, "--seed", "seed = -1 violates seed >= 0"},
      {"samples: 1000000000000\n", 1000000000000LL, std::nullopt, "--samples",
       "samples = 1000000000000 violates samples <= "},
  };
  for (const Case& c : cases) {
    std::string from_file, from_flag;
    try {
      ParseStudy(std::string("name: x\n") + c.file_text, "bad.yaml", DefaultScenario());
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.where(), "bad.yaml:2");
      from_file = std::string(e.what()).substr(e.where().size() + 2);
    }
    try {
      ParseStudy("name: x\nsamples: 4\nseed: 3\n", "good.yaml", DefaultScenario(),
                 StudyFlags(c.samples, c.seed));
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.where(), c.flag);
      from_flag = std::string(e.what()).substr(e.where().size() + 2);
    }
    EXPECT_EQ(from_file.rfind(c.body, 0), 0u) << from_file;
    EXPECT_EQ(from_flag, from_file);
  }
  // a good flag value replaces the file's
  const Study st = ParseStudy("samples: 4\nseed: 3\n", "good.yaml", DefaultScenario(), StudyFlags(9, 0));
  EXPECT_EQ(st.samples, 9);
  EXPECT_EQ(st.seed, 0u);
}

TEST(StudyFile, MissingFileIsAConfigError) {
  EXPECT_THROW(LoadStudy("/nonexistent/study.yaml", DefaultScenario()), ConfigError);
}

TEST(StudyFile, NoiseSeedIsExactAsADoubleAndDiffersFromTheSeed) {
  for (std::uint64_t seed : {0ull, 1ull, 12345ull, ~0ull}) {
    const std::uint64_t n = NoiseSeed(seed);
    EXPECT_LT(n, 1ull << 53);
    EXPECT_EQ(static_cast<std::uint64_t>(static_cast<double>(n)), n);
    EXPECT_NE(n, seed);
  }
  EXPECT_NE(NoiseSeed(1), NoiseSeed(2));
}

}  // namespace
}  // namespace ftq::robustness
