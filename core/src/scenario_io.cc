#include "ftq/scenario_io.h"

#include "ftq/json_fields.h"
#include "ftq/metric_table.h"
#include "ftq/result_record.h"
#include "ftq/yaml_fields.h"

namespace ftq {

Scenario DefaultScenario() { return Scenario{}; }

namespace {

/// `s` with the keys of `text` and then `overrides` read on top, validated and checked.
Scenario ReadOnto(Scenario s, const std::string& text, const std::string& file,
                  const std::vector<std::string>& overrides, const ScenarioCheck& check) {
  const ConfigDocument doc(text, file, {overrides, {}, "--set"});
  doc.Read(s, [](YamlReader& r, Scenario& v) { VisitScenario(r, v); });
  doc.Check([&] {
    s.Validate();
    if (check) check(s);
  });
  return s;
}

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides, const ScenarioCheck& check) {
  return ReadOnto(DefaultScenario(), text, file, overrides, check);
}

Scenario OverrideScenario(const Scenario& base, const std::vector<std::string>& overrides,
                          const std::string& file, const ScenarioCheck& check) {
  return ReadOnto(base, "", file, overrides, check);
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides,
                      const ScenarioCheck& check) {
  if (path.empty()) return ParseScenario("", "(built-in paper scenario)", overrides, check);
  return ParseScenario(ReadTextFile(path), path, overrides, check);
}

std::string ScenarioToYaml(const Scenario& s) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  YamlWriter w(out);
  VisitScenario(w, s);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

nlohmann::json ScenarioToJson(const Scenario& s) {
  return ToJson(s, [](JsonWriter& w, const Scenario& v) { VisitScenario(w, v); });
}

nlohmann::json MetricsToJson(const Metrics& m) {
  nlohmann::json j = nlohmann::json::object();
  // SPEC §6: a settling time the run did not reach is null, never a number.
  for (int k = 0; k < kMetricCount; ++k) {
    j[MetricTable()[k].name] = OrNull(MetricValue(m, k));
  }
  j["duration"] = m.duration;
  j["position_settled"] = m.position_settled;
  j["attitude_settled"] = m.attitude_settled;
  return j;
}

nlohmann::json SimulationSummaryToJson(const Scenario& s, const InstanceResult& r,
                                       const std::string& scenario_file,
                                       const std::vector<std::string>& overrides) {
  std::string replay = "ftquad simulate";
  if (!scenario_file.empty()) replay += " --scenario " + ShellWord(scenario_file);
  for (const std::string& o : overrides) replay += " --set " + ShellWord(o);
  nlohmann::json summary = ResultRecordJson(r, s.simulation, {replay + " --out DIR", {}, {}});
  summary["format"] = "ftquad-simulate-summary/2";
  summary["final_state"] = r.final_state;
  summary["scenario"] = ScenarioToJson(s);
  return summary;
}

}  // namespace ftq
