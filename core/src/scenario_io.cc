#include "ftq/scenario_io.h"

#include <fstream>
#include <sstream>

#include "ftq/json_fields.h"
#include "ftq/metric_table.h"
#include "ftq/yaml_fields.h"

namespace ftq {

Scenario DefaultScenario() { return Scenario{}; }

Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides, const ScenarioCheck& check) {
  YamlSource src{file, {}};
  YAML::Node root = LoadYamlText(text, file);
  RequireMap(root, "", src);
  for (const auto& o : overrides) ApplyOverride(root, o, src);
  Scenario s = DefaultScenario();
  YamlReader reader(root, "", src);
  VisitScenario(reader, s);
  reader.Finish();
  try {
    s.Validate();
    if (check) check(s);
  } catch (const FieldError& e) {
    src.Fail(NodeAt(root, e.path()), e.path(), e.what());
  }
  return s;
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
  nlohmann::json j = nlohmann::json::object();
  JsonWriter w(j);
  VisitScenario(w, s);
  return j;
}

nlohmann::json MetricsToJson(const Metrics& m) {
  nlohmann::json j = nlohmann::json::object();
  // SPEC §6: a settling time the run did not reach is null, never a number.
  for (int k = 0; k < kMetricCount; ++k) {
    const auto v = MetricValue(m, k);
    j[MetricTable()[k].name] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  }
  j["duration"] = m.duration;
  j["position_settled"] = m.position_settled;
  j["attitude_settled"] = m.attitude_settled;
  return j;
}

}  // namespace ftq
