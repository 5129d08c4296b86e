// Options of `ftquad verify`: a plain aggregate with in-class defaults, one field list
// (VisitVerifyOptions) that serves the YAML reader, the JSON echo in report.json and `--option`
// overrides, and one Validate() naming the field, the value and the broken rule.
// docs/verify-reference.md documents every key.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "ftq/fixed_time_bound.h"
#include "ftq/monte_carlo.h"
#include "ftq/yaml_fields.h"

namespace ftq::verify {

/// Initial conditions around the scenario's start: the engine's model (ftq/monte_carlo.h documents
/// the draws).
using SamplingOptions = InitialStateSampling;

/// Tolerances δ of SPEC §6: δ_pos on ‖ξ1‖ [m] and δ_att on ‖Z1‖ [rad] (ftq::SettlingTolerances), and
/// a dwell.
struct SettlingOptions : SettlingTolerances {
  /// A subsystem counts as settled only if it stayed inside for at least this long before t_end:
  /// t_end − t_s ≥ min_dwell [s], ≥ 0. 0 is SPEC §6 exactly; a positive dwell keeps an oscillating
  /// error that happens to be inside during the last few steps from counting as settled.
  double min_dwell = 0.0;
};

struct StatisticsOptions {
  double confidence = 0.95;  ///< c of the Clopper–Pearson bound, 0 < c < 1
  double epsilon = 0.01;     ///< target violation probability ε for the samples-needed figure, (0, 1)
  /// A diverged run (a status with time and cause, never a settling time) counts as a violation of
  /// the fixed-time claim, which promises bounded signals. false: it counts as inconclusive.
  bool diverged_is_violation = true;
};

struct FalsificationOptions {
  int starts = 4;              ///< local searches, each from one of the worst samples; 0 = off
  int evaluations = 60;        ///< simulations per start (NLopt maxeval), ≥ 1
  std::string algorithm = "LN_SBPLX";  ///< derivative-free NLopt algorithm (LN_* or GN_*)
  double initial_step = 0.25;  ///< first step in unit-box coordinates (the box is [−1, 1]^d), (0, 2]
  double xtol = 1e-3;          ///< stop when a step changes every unit coordinate by less, > 0
};

struct LyapunovOptions {
  int runs = 4;              ///< runs re-simulated with a recording at every step; 0 = off
  double fit_radius = 3.0;   ///< Ω_z = [−R, R]² of each network's input (e1, e2), R > 0
  int fit_stride = 5;        ///< fit every k-th recorded sample, ≥ 1
  double ridge = 1e-8;       ///< λ: min Σ(S W − f)² + λ N ‖W‖² (N samples); ≥ 0
  /// Also try λ ∈ {1e-6, 1e-4, 1e-2, 1, 100} and keep the fit with the smallest C: least squares
  /// does not pick the weights that make the residual set smallest, and with an ill-conditioned
  /// basis the plain fit buys a small δ̄ with an enormous θ = ‖W‖².
  bool ridge_sweep = true;
};

struct VerifyOptions {
  long long samples = 1000;  ///< Monte-Carlo samples N, ≥ 1
  long long seed = 1;        ///< seed of every sample's stream, ≥ 0
  double eta = 0.5;          ///< Lemma 4's η in T_max, 0 < η < 1
  /// The bound (SPEC §5a) that drives `verdict`, the summary counts and the falsifier's objective:
  /// printed (Lemma 4 as printed, the paper's claim), corrected or tight (T*). Verdicts against all
  /// three are reported whichever it is.
  BoundKind bound = BoundKind::kPrinted;
  long long chunk = 1024;    ///< instances per SimulateBatch call (memory and progress), ≥ 1
  int threads = 0;           ///< worker threads, 0 = all cores; results do not depend on it
  SamplingOptions sampling;
  SettlingOptions settling;
  StatisticsOptions statistics;
  FalsificationOptions falsification;
  LyapunovOptions lyapunov;
  /// Throws FieldError whose path is the dotted key ("settling.position").
  void Validate() const;
};

// ---- field list ---------------------------------------------------------------------------------
// Visitor: Field(key, double&), Field(key, Vec3&), Field(key, bool&), Field(key, std::string&),
// Field(key, int&), Field(key, long long&), Enum(key, E&, names), Section(key, visit_children).

template <class V, class O> void VisitVerifyOptions(V& v, O& o) {
  v.Field("samples", o.samples);
  v.Field("seed", o.seed);
  v.Field("eta", o.eta);
  v.Enum("bound", o.bound, kBoundKindNames);
  v.Field("chunk", o.chunk);
  v.Field("threads", o.threads);
  v.Section("sampling", [&](V& c) {
    c.Enum("mode", o.sampling.mode, kSampleModeNames);
    c.Field("position", o.sampling.position);
    c.Field("velocity", o.sampling.velocity);
    c.Field("attitude", o.sampling.attitude);
    c.Field("body_rates", o.sampling.body_rates);
    c.Field("shells", o.sampling.shells);
    c.Field("shell_min", o.sampling.shell_min);
    c.Field("shell_max", o.sampling.shell_max);
  });
  v.Section("settling", [&](V& c) {
    c.Field("position", o.settling.position);
    c.Field("attitude", o.settling.attitude);
    c.Field("min_dwell", o.settling.min_dwell);
  });
  v.Section("statistics", [&](V& c) {
    c.Field("confidence", o.statistics.confidence);
    c.Field("epsilon", o.statistics.epsilon);
    c.Field("diverged_is_violation", o.statistics.diverged_is_violation);
  });
  v.Section("falsification", [&](V& c) {
    c.Field("starts", o.falsification.starts);
    c.Field("evaluations", o.falsification.evaluations);
    c.Field("algorithm", o.falsification.algorithm);
    c.Field("initial_step", o.falsification.initial_step);
    c.Field("xtol", o.falsification.xtol);
  });
  v.Section("lyapunov", [&](V& c) {
    c.Field("runs", o.lyapunov.runs);
    c.Field("fit_radius", o.lyapunov.fit_radius);
    c.Field("fit_stride", o.lyapunov.fit_stride);
    c.Field("ridge", o.lyapunov.ridge);
    c.Field("ridge_sweep", o.lyapunov.ridge_sweep);
  });
}

/// Reads options from YAML text (keys absent keep their defaults), then applies "key.path=value"
/// overrides (--option) and the values of dedicated flags (--samples ...: a message names the
/// flag), and validates. Errors are ConfigError "file:line: key = value violates rule".
VerifyOptions ParseVerifyOptions(const std::string& text, const std::string& file,
                                 const std::vector<std::string>& overrides = {},
                                 const std::vector<FlagValue>& flags = {});
/// Reads a file, or the defaults (with overrides) when `path` is empty.
VerifyOptions LoadVerifyOptions(const std::string& path, const std::vector<std::string>& overrides = {},
                                const std::vector<FlagValue>& flags = {});
nlohmann::json VerifyOptionsToJson(const VerifyOptions& o);

}  // namespace ftq::verify
