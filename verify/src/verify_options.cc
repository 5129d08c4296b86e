#include "ftq/verify/verify_options.h"

#include <nlopt.h>

#include <cmath>

#include "ftq/json_fields.h"
#include "ftq/limits.h"

namespace ftq::verify {

void VerifyOptions::Validate() const {
  RequireField(samples >= 1, "samples", samples, "samples >= 1");
  RequireField(WithinLimit(kMaxSamples, static_cast<double>(samples)), "samples", samples,
               LimitRule(kMaxSamples, "samples"));
  RequireField(seed >= 0, "seed", seed, "seed >= 0");
  RequireField(eta > 0.0 && eta < 1.0, "eta", eta, "0 < eta < 1");
  RequireField(chunk >= 1, "chunk", chunk, "chunk >= 1");
  RequireField(threads >= 0, "threads", threads, "threads >= 0 (0 = all cores)");
  sampling.Validate("sampling");
  settling.Validate("settling");
  RequireField(settling.min_dwell >= 0.0 && std::isfinite(settling.min_dwell), "settling.min_dwell",
               settling.min_dwell, "settling.min_dwell >= 0");
  RequireField(statistics.confidence > 0.0 && statistics.confidence < 1.0, "statistics.confidence",
               statistics.confidence, "0 < confidence < 1");
  // below 1e-15 the zero-violation sample count ln(1-c)/ln(1-epsilon) leaves every integer type
  RequireField(statistics.epsilon >= 1e-15 && statistics.epsilon < 1.0, "statistics.epsilon",
               statistics.epsilon, "1e-15 <= epsilon < 1");
  RequireField(falsification.starts >= 0, "falsification.starts", falsification.starts,
               "starts >= 0 (0 = off)");
  RequireField(falsification.evaluations >= 1, "falsification.evaluations", falsification.evaluations,
               "evaluations >= 1");
  const nlopt_algorithm algo = nlopt_algorithm_from_string(falsification.algorithm.c_str());
  const bool derivative_free =
      falsification.algorithm.rfind("LN_", 0) == 0 || falsification.algorithm.rfind("GN_", 0) == 0;
  RequireFieldText(
      static_cast<int>(algo) >= 0 && derivative_free, "falsification.algorithm",
      "'" + falsification.algorithm + "'",
      "a derivative-free NLopt algorithm name (LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA, GN_DIRECT_L, ...)");
  RequireField(falsification.initial_step > 0.0 && falsification.initial_step <= 2.0,
               "falsification.initial_step", falsification.initial_step, "0 < initial_step <= 2");
  RequireField(falsification.xtol > 0.0, "falsification.xtol", falsification.xtol, "xtol > 0");
  RequireField(lyapunov.runs >= 0, "lyapunov.runs", lyapunov.runs, "runs >= 0 (0 = off)");
  RequireField(lyapunov.fit_radius > 0.0 && std::isfinite(lyapunov.fit_radius), "lyapunov.fit_radius",
               lyapunov.fit_radius, "fit_radius > 0");
  RequireField(lyapunov.fit_stride >= 1, "lyapunov.fit_stride", lyapunov.fit_stride, "fit_stride >= 1");
  RequireField(lyapunov.ridge >= 0.0 && std::isfinite(lyapunov.ridge), "lyapunov.ridge", lyapunov.ridge,
               "ridge >= 0");
}

VerifyOptions ParseVerifyOptions(const std::string& text, const std::string& file,
                                 const std::vector<std::string>& overrides,
                                 const std::vector<FlagValue>& flags) {
  const ConfigDocument doc(text, file, {overrides, flags, "--option"});
  VerifyOptions opts;
  doc.Read(opts, [](YamlReader& r, VerifyOptions& o) { VisitVerifyOptions(r, o); });
  doc.Check([&] { opts.Validate(); });
  return opts;
}

VerifyOptions LoadVerifyOptions(const std::string& path, const std::vector<std::string>& overrides,
                                const std::vector<FlagValue>& flags) {
  if (path.empty()) return ParseVerifyOptions("", "(default verify options)", overrides, flags);
  return ParseVerifyOptions(ReadTextFile(path), path, overrides, flags);
}

nlohmann::json VerifyOptionsToJson(const VerifyOptions& o) {
  return ToJson(o, [](JsonWriter& w, const VerifyOptions& v) { VisitVerifyOptions(w, v); });
}

}  // namespace ftq::verify
