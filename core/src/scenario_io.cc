#include "ftq/scenario_io.h"

#include <fstream>
#include <sstream>

#include "ftq/yaml_fields.h"

namespace ftq {
namespace {

/// Finds the node a dotted path ("gains.rho11") names, for pointing a Validate() error at its line.
YAML::Node NodeAt(const YAML::Node& root, const std::string& path) {
  YAML::Node node;
  node.reset(root);
  size_t start = 0;
  while (start <= path.size()) {
    const size_t dot = path.find('.', start);
    std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const auto bracket = key.find('[');
    if (bracket != std::string::npos) key = key.substr(0, bracket);
    if (!node.IsMap()) return YAML::Node();
    const YAML::Node child = node[key];
    if (!child.IsDefined()) return YAML::Node();
    node.reset(child);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& j) : j_(j) {}
  void Field(const char* key, double v) { j_[key] = v; }
  void Field(const char* key, const Vec3& v) { j_[key] = {v[0], v[1], v[2]}; }
  void Field(const char* key, bool v) { j_[key] = v; }
  void Field(const char* key, const std::string& v) { j_[key] = v; }
  template <class E, size_t N>
  void Enum(const char* key, E v, const std::array<const char*, N>& names) {
    j_[key] = names[static_cast<size_t>(v)];
  }
  template <class F>
  void Section(const char* key, F&& visit) {
    nlohmann::json child = nlohmann::json::object();
    JsonWriter w(child);
    visit(w);
    j_[key] = child;
  }

 private:
  nlohmann::json& j_;
};

}  // namespace

Scenario DefaultScenario() { return Scenario{}; }

Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides) {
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
  } catch (const FieldError& e) {
    src.Fail(NodeAt(root, e.path()), e.path(), e.what());
  }
  return s;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return ParseScenario("", "(built-in paper scenario)", overrides);
  YamlSource src{path, {}};
  std::ifstream probe(path);
  if (!probe) throw ConfigError(path, "", "cannot open scenario file");
  std::stringstream ss;
  ss << probe.rdbuf();
  return ParseScenario(ss.str(), path, overrides);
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
  return {
      {"ise_position", m.ise_position},
      {"iae_position", m.iae_position},
      {"itae_position", m.itae_position},
      {"rms_position_error", m.rms_position},
      {"max_position_error", m.max_position},
      {"ise_attitude", m.ise_attitude},
      {"iae_attitude", m.iae_attitude},
      {"itae_attitude", m.itae_attitude},
      {"rms_attitude_error", m.rms_attitude},
      {"max_attitude_error", m.max_attitude},
      {"control_effort_thrust", m.control_effort_thrust},
      {"control_effort_torque", m.control_effort_torque},
      {"max_thrust", m.max_thrust},
      {"max_tilt", m.max_tilt},
      {"duration", m.duration},
  };
}

}  // namespace ftq
