#include "ftq/verify/verify_options.h"

#include <nlopt.h>

#include <cmath>
#include <optional>
#include <sstream>

#include "ftq/json_fields.h"
#include "ftq/limits.h"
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

}  // namespace

void VerifyOptions::Validate() const {
  Require(samples >= 1, "samples", std::to_string(samples), "samples >= 1");
  Require(WithinLimit(kMaxSamples, static_cast<double>(samples)), "samples", std::to_string(samples),
          LimitRule(kMaxSamples, "samples"));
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
  // below 1e-15 the zero-violation sample count ln(1-c)/ln(1-epsilon) leaves every integer type
  Require(statistics.epsilon >= 1e-15 && statistics.epsilon < 1.0, "statistics.epsilon",
          statistics.epsilon, "1e-15 <= epsilon < 1");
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

VerifyOptions ParseVerifyOptionsOrThrow(const std::string& text, const std::string& file,
                                        const std::vector<std::string>& overrides,
                                        const std::vector<FlagValue>& flags) {
  YamlSource src{file, {}, "--option"};
  YAML::Node root = LoadYamlText(text, file);
  RequireMap(root, "", src);
  for (const auto& o : overrides) ApplyOverride(root, o, src);
  for (const auto& f : flags) ApplyOverride(root, f.assignment, src, f.flag);
  VerifyOptions opts;
  YamlReader reader(root, "", src);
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
                                 const std::vector<std::string>& overrides,
                                 const std::vector<FlagValue>& flags) {
  return ParseVerifyOptionsOrThrow(text, file, overrides, flags);
}

VerifyOptions LoadVerifyOptions(const std::string& path, const std::vector<std::string>& overrides,
                                const std::vector<FlagValue>& flags) {
  if (path.empty()) return ParseVerifyOptions("", "(default verify options)", overrides, flags);
  return ParseVerifyOptions(ReadTextFile(path), path, overrides, flags);
}

nlohmann::json VerifyOptionsToJson(const VerifyOptions& o) {
  nlohmann::json j = nlohmann::json::object();
  JsonWriter w(j);
  VisitVerifyOptions(w, o);
  return j;
}

}  // namespace ftq::verify
