#include "ftq/verify/verify_options.h"

#include <nlopt.h>

#include <cmath>
#include <optional>
#include <sstream>

#include "ftq/json_fields.h"
#include "ftq/yaml_fields.h"
#include "text.h"

namespace ftq::verify {
namespace {

using internal::Num;

void Require(bool ok, const std::string& path, const std::string& value, const std::string& rule) {
  if (!ok) throw FieldError(path, path + " = " + value + " violates " + rule);
}
void Require(bool ok, const std::string& path, double value, const std::string& rule) {
  Require(ok && !std::isnan(value), path, Num(value), rule);
}

/// The verify file's reader: the scenario's YamlReader plus whole-number fields.
class OptionsReader {
 public:
  OptionsReader(const YAML::Node& map, std::string prefix, const YamlSource& src)
      : map_(map), prefix_(std::move(prefix)), src_(src) {}
  void Field(const char* key, double& v) { Read(key, [&](auto& n) { v = ReadDouble(n, Path(key), src_); }); }
  void Field(const char* key, Vec3& v) { Read(key, [&](auto& n) { v = ReadVec3(n, Path(key), src_); }); }
  void Field(const char* key, bool& v) { Read(key, [&](auto& n) { v = ReadBool(n, Path(key), src_); }); }
  void Field(const char* key, std::string& v) {
    Read(key, [&](auto& n) { v = ReadString(n, Path(key), src_); });
  }
  void Field(const char* key, long long& v) {
    Read(key, [&](auto& n) { v = ReadInteger(n, Path(key), src_); });
  }
  void Field(const char* key, int& v) {
    Read(key, [&](auto& n) {
      const long long x = ReadInteger(n, Path(key), src_);
      if (x < -2147483647LL || x > 2147483647LL) {
        src_.Fail(n, Path(key), Path(key) + " = " + Describe(n) + ": out of range");
      }
      v = static_cast<int>(x);
    });
  }
  template <class E, size_t N>
  void Enum(const char* key, E& v, const std::array<const char*, N>& names) {
    Read(key, [&](auto& n) { v = ReadEnum<E>(n, Path(key), src_, names); });
  }
  template <class F>
  void Section(const char* key, F&& visit) {
    keys_.push_back(key);
    const auto n = Child(key);
    if (!n) return;
    RequireMap(*n, Path(key), src_);
    OptionsReader child(*n, Path(key), src_);
    visit(child);
    child.Finish();
  }
  void Finish() const { CheckKeys(map_, prefix_, keys_, src_); }

 private:
  template <class F>
  void Read(const char* key, F&& read) {
    keys_.push_back(key);
    if (const auto n = Child(key)) read(*n);
  }
  std::optional<YAML::Node> Child(const char* key) const { return ChildOf(map_, key, Path(key), src_); }
  std::string Path(const char* key) const { return JoinKey(prefix_, key); }
  YAML::Node map_;
  std::string prefix_;
  const YamlSource& src_;
  std::vector<std::string> keys_;
};

}  // namespace

void VerifyOptions::Validate() const {
  Require(samples >= 1, "samples", std::to_string(samples), "samples >= 1");
  Require(seed >= 0, "seed", std::to_string(seed), "seed >= 0");
  Require(eta > 0.0 && eta < 1.0, "eta", eta, "0 < eta < 1");
  Require(chunk >= 1, "chunk", std::to_string(chunk), "chunk >= 1");
  Require(threads >= 0, "threads", std::to_string(threads), "threads >= 0 (0 = all cores)");
  sampling.Validate("sampling");
  Require(settling.position > 0.0 && std::isfinite(settling.position), "settling.position",
          settling.position, "settling.position > 0");
  Require(settling.attitude > 0.0 && std::isfinite(settling.attitude), "settling.attitude",
          settling.attitude, "settling.attitude > 0");
  Require(settling.min_dwell >= 0.0 && std::isfinite(settling.min_dwell), "settling.min_dwell",
          settling.min_dwell, "settling.min_dwell >= 0");
  Require(statistics.confidence > 0.0 && statistics.confidence < 1.0, "statistics.confidence",
          statistics.confidence, "0 < confidence < 1");
  Require(statistics.epsilon > 0.0 && statistics.epsilon < 1.0, "statistics.epsilon",
          statistics.epsilon, "0 < epsilon < 1");
  Require(falsification.starts >= 0, "falsification.starts", std::to_string(falsification.starts),
          "starts >= 0 (0 = off)");
  Require(falsification.evaluations >= 1, "falsification.evaluations",
          std::to_string(falsification.evaluations), "evaluations >= 1");
  const nlopt_algorithm algo = nlopt_algorithm_from_string(falsification.algorithm.c_str());
  const bool derivative_free =
      falsification.algorithm.rfind("LN_", 0) == 0 || falsification.algorithm.rfind("GN_", 0) == 0;
  Require(static_cast<int>(algo) >= 0 && derivative_free, "falsification.algorithm",
          "'" + falsification.algorithm + "'",
          "a derivative-free NLopt algorithm name (LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA, GN_DIRECT_L, ...)");
  Require(falsification.initial_step > 0.0 && falsification.initial_step <= 2.0,
          "falsification.initial_step", falsification.initial_step, "0 < initial_step <= 2");
  Require(falsification.xtol > 0.0, "falsification.xtol", falsification.xtol, "xtol > 0");
  Require(lyapunov.runs >= 0, "lyapunov.runs", std::to_string(lyapunov.runs), "runs >= 0 (0 = off)");
  Require(lyapunov.fit_radius > 0.0 && std::isfinite(lyapunov.fit_radius), "lyapunov.fit_radius",
          lyapunov.fit_radius, "fit_radius > 0");
  Require(lyapunov.fit_stride >= 1, "lyapunov.fit_stride", std::to_string(lyapunov.fit_stride),
          "fit_stride >= 1");
  Require(lyapunov.ridge >= 0.0 && std::isfinite(lyapunov.ridge), "lyapunov.ridge", lyapunov.ridge,
          "ridge >= 0");
}

namespace {

/// The core's reader names command-line values "--set key"; verify options come from --option.
[[noreturn]] void RethrowAsOption(const ConfigError& e) {
  const std::string kSet = "--set ";
  if (e.where().rfind(kSet, 0) != 0) throw e;
  const std::string where = "--option " + e.where().substr(kSet.size());
  throw ConfigError(where, e.key(), std::string(e.what()).substr(e.where().size() + 2));
}

VerifyOptions ParseVerifyOptionsOrThrow(const std::string& text, const std::string& file,
                                        const std::vector<std::string>& overrides) {
  YamlSource src{file, {}};
  YAML::Node root = LoadYamlText(text, file);
  RequireMap(root, "", src);
  for (const auto& o : overrides) ApplyOverride(root, o, src);
  VerifyOptions opts;
  OptionsReader reader(root, "", src);
  VisitVerifyOptions(reader, opts);
  reader.Finish();
  try {
    opts.Validate();
  } catch (const FieldError& e) {
    src.Fail(NodeAt(root, e.path()), e.path(), e.what());
  }
  return opts;
}

}  // namespace

VerifyOptions ParseVerifyOptions(const std::string& text, const std::string& file,
                                 const std::vector<std::string>& overrides) {
  try {
    return ParseVerifyOptionsOrThrow(text, file, overrides);
  } catch (const ConfigError& e) {
    RethrowAsOption(e);
  }
}

VerifyOptions LoadVerifyOptions(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return ParseVerifyOptions("", "(default verify options)", overrides);
  return ParseVerifyOptions(ReadTextFile(path), path, overrides);
}

nlohmann::json VerifyOptionsToJson(const VerifyOptions& o) {
  nlohmann::json j = nlohmann::json::object();
  JsonWriter w(j);
  VisitVerifyOptions(w, o);
  return j;
}

}  // namespace ftq::verify
