// Scenario files: every key read, and bad input rejected with file:line, key, value and reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ftq/scenario_io.h"
#include "ftq/yaml_fields.h"
#include "../key_collector.h"

namespace ftq {
namespace {

/// The message ParseScenario throws for `text` (file name "bad.yaml"), or "" if it parsed.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParseScenario(text, "bad.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioFile, EmptyFileIsTheBuiltInPaperScenario) {
  const Scenario s = ParseScenario("", "empty.yaml");
  EXPECT_EQ(ScenarioToJson(s), ScenarioToJson(DefaultScenario()));
  EXPECT_TRUE(s.controller.safeguard);
  EXPECT_EQ(s.trajectory.type, TrajectoryType::kPaper);
  EXPECT_EQ(s.gains.rho11[0], 21.0);
  EXPECT_EQ(s.simulation.t_end, 50.0);
}

TEST(ScenarioFile, ShippedFilesParse) {
  for (const auto& entry : std::filesystem::directory_iterator(FTQ_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(entry.path().string())) << entry.path();
  }
  EXPECT_FALSE(LoadScenario(std::string(FTQ_SCENARIO_DIR) + "/paper-literal.yaml").controller.safeguard);
  // paper.yaml spells out the built-in scenario
  EXPECT_EQ(ScenarioToJson(LoadScenario(std::string(FTQ_SCENARIO_DIR) + "/paper.yaml")),
            ScenarioToJson(DefaultScenario()));
}

TEST(ScenarioFile, YamlWriterRoundTrips) {
  Scenario s;
  s.name = "round trip";
  s.gains.rho11 = {1.5, 2.5, 3.25};
  s.gains.mu = 1.1;
  s.controller.switching = Switching::kNorm;
  s.plant.gyro = GyroModel::kPaper;
  s.trajectory.type = TrajectoryType::kFigureEight;
  s.simulation.dt = 1.0 / 3000.0;  // not short in decimal: needs full precision
  s.simulation.t_end = 3.0;
  s.simulation.record_interval = 10.0 / 3000.0;
  s.disturbances.gust_sigma = {0.1, 0.2, 0.3};
  const Scenario back = ParseScenario(ScenarioToYaml(s), "written.yaml");
  EXPECT_EQ(ScenarioToJson(back), ScenarioToJson(s));
}

TEST(ScenarioFile, SetOverridesAnyKey) {
  const Scenario s = ParseScenario("gains:\n  mu: 1.2\n", "f.yaml",
                                   {"gains.rho11=[1,2,3]", "controller.safeguard=false",
                                    "trajectory.type=helix", "gains.mu=1.05", "name=x"});
  EXPECT_EQ(s.gains.rho11[2], 3.0);
  EXPECT_FALSE(s.controller.safeguard);
  EXPECT_EQ(s.trajectory.type, TrajectoryType::kHelix);
  EXPECT_EQ(s.gains.mu, 1.05);
  EXPECT_EQ(s.name, "x");
}

struct BadCase {
  const char* text;
  std::vector<std::string> overrides;
  std::vector<std::string> expected_parts;  ///< every one must appear in the message
};

TEST(ScenarioFile, BadInputNamesFileLineKeyValueAndReason) {
  const BadCase cases[] = {
      {"gains:\n  rhoo11: 3\n", {}, {"bad.yaml:2", "gains.rhoo11", "unknown key", "rho11"}},
      {"gainz:\n  rho11: 3\n", {}, {"bad.yaml:1", "'gainz'", "unknown key"}},
      {"gains:\n  mu: abc\n", {}, {"bad.yaml:2", "gains.mu", "'abc'", "violates gains.mu is a number"}},
      {"gains:\n  mu: 0.9\n", {}, {"bad.yaml:2", "gains.mu = 0.9", "mu > 1"}},
      {"plant:\n  inertia: [1, -2, 3]\n", {}, {"bad.yaml:2", "plant.inertia = -2", "inertia > 0"}},
      {"gains:\n  rho11: [1, 2]\n", {}, {"bad.yaml:2", "gains.rho11", "list of 2", "list of 3 numbers"}},
      {"controller:\n  switching: sometimes\n", {}, {"bad.yaml:2", "controller.switching", "'sometimes'", "component, norm"}},
      {"controller:\n  safeguard: maybe\n", {}, {"bad.yaml:2", "controller.safeguard", "'maybe'", "true or false"}},
      {"gains: 5\n", {}, {"bad.yaml:1", "gains", "'5'", "mapping"}},
      {"gains:\n  mu:\n", {}, {"bad.yaml:2", "gains.mu", "no value"}},
      {"simulation:\n  t_end: 1\n  dt: 0.3\n", {}, {"bad.yaml:3", "simulation.dt = 0.3", "whole number"}},
      {"simulation:\n  record_interval: 0.0015\n", {}, {"simulation.record_interval = 0.0015", "multiple of dt"}},
      {"gains: [1, 2\n", {}, {"bad.yaml:", "YAML syntax error"}},
      {"", {"gains.rhoo=1"}, {"--set gains.rhoo", "unknown key"}},
      {"", {"simulation.dt=0"}, {"--set simulation.dt", "simulation.dt = 0", "dt > 0"}},
      {"", {"gains.mu"}, {"--set gains.mu", "key.path=value"}},
      {"gains:\n  mu: 1.1\n", {"gains.mu.x=1"}, {"--set gains.mu.x", "gains.mu is not a section"}},
      {"", {"gains.mu.x=1"}, {"--set gains.mu.x", "gains.mu", "violates gains.mu is a number"}},
      {"initial:\n  attitude: [0, 1.6, 0]\n", {}, {"bad.yaml:2", "initial.attitude = 1.6", "divergence_angle_deg"}},
  };
  for (const BadCase& c : cases) {
    const std::string msg = ErrorOf(c.text, c.overrides);
    ASSERT_FALSE(msg.empty()) << "accepted: " << c.text;
    for (const std::string& part : c.expected_parts) {
      EXPECT_NE(msg.find(part), std::string::npos) << "message '" << msg << "' lacks '" << part << "'";
    }
  }
}

TEST(ScenarioFile, NodeAtFollowsIndicesAndBracketedKeys) {
  const YAML::Node root = LoadYamlText("p:\n  a[1]: {lower: 3}\nl:\n  - {x: 1}\n  - {x: 2}\n", "f.yaml");
  EXPECT_EQ(NodeAt(root, "p.a[1].lower").Mark().line, 1);  // a key written with brackets
  EXPECT_EQ(NodeAt(root, "l[1].x").Mark().line, 4);        // an index into a list
  EXPECT_FALSE(NodeAt(root, "p.a[2]").IsDefined());
}

TEST(ScenarioFile, AMessageNamesTheLineOfTheKeyEvenForABlockValue) {
  // the block of rho11 starts on line 3, its key is on line 2: a rule about the entry names line 2
  const ConfigDocument doc("parameters:\n  rho11:\n    lower: 1\n    upper: 2\nl:\n  - {x: 1}\n  - {x: 2}\n",
                           "f.yaml");
  EXPECT_EQ(doc.Where("parameters.rho11"), "f.yaml:2");
  EXPECT_EQ(doc.Where("parameters.rho11.upper"), "f.yaml:4");
  EXPECT_EQ(doc.Where("l[1]"), "f.yaml:7");
  EXPECT_EQ(doc.Where("l[1].x"), "f.yaml:7");
  EXPECT_EQ(doc.Where("absent.key"), "f.yaml");
  EXPECT_EQ(WhereInFile("/nonexistent.yaml", "a"), "/nonexistent.yaml");
}

TEST(ScenarioFile, MissingFileIsAClearError) {
  try {
    LoadScenario("/nonexistent/scenario.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ftq

namespace ftq {
namespace {

using ftq::testing::KeyCollector;

TEST(ScenarioReference, DocumentsEveryKey) {
  std::ifstream in(FTQ_DOCS_DIR "/scenario-reference.md");
  ASSERT_TRUE(in) << "docs/scenario-reference.md";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Scenario s;
  KeyCollector c;
  VisitScenario(c, s);
  ASSERT_GT(c.keys.size(), 50u);
  std::string section;
  for (const std::string& full : c.keys) {
    const auto dot = full.find('.');
    const std::string sec = dot == std::string::npos ? "" : full.substr(0, dot);
    const std::string key = dot == std::string::npos ? full : full.substr(dot + 1);
    // the key appears as `key` in a table row after the heading of its section
    const size_t heading = sec.empty() ? 0 : doc.find("## `" + sec + "`");
    ASSERT_NE(heading, std::string::npos) << "no section heading for " << sec;
    EXPECT_NE(doc.find("| `" + key + "` |", heading), std::string::npos) << "undocumented key " << full;
  }
}

}  // namespace
}  // namespace ftq
