#include "ftq/tuning/tuning_spec.h"

#include <nlopt.h>

#include <cctype>
#include <cmath>

#include "ftq/format.h"
#include "ftq/json_fields.h"
#include "ftq/limits.h"
#include "ftq/tuning/cost.h"
#include "ftq/tuning/parameter_space.h"
#include "ftq/yaml_fields.h"

namespace ftq::tuning {
namespace {

bool NonNegative(double x) { return x >= 0.0 && std::isfinite(x); }
std::string Quoted(const std::string& s) { return "'" + s + "'"; }

/// A rule whose message names `key` and whose line is that of `at`: the entry of a key that is
/// absent, or the entry of a parameter whose name is at fault.
[[noreturn]] void FailAt(const std::string& at, const std::string& key, const std::string& value,
                         const std::string& rule) {
  throw FieldError(at, Violation(key, value, rule));
}

/// "ftbnn: rho11, ...; pid: ...; se3: ...": the names a free parameter can have.
std::string KnownGains() {
  std::string list;
  for (ControllerType t : {ControllerType::kFtbnn, ControllerType::kPid, ControllerType::kSe3}) {
    list += std::string(list.empty() ? "" : "; ") + kControllerTypeNames[static_cast<int>(t)] + ": ";
    std::string names;
    for (const auto& g : GainNames(t)) names += (names.empty() ? "" : ", ") + g;
    list += names;
  }
  return list;
}

/// NLopt's own name of the algorithm ("GN_DIRECT_L"), "" for an unknown one.
std::string Code(const std::string& name) {
  const int a = AlgorithmFromName(name);
  return a < 0 ? "" : nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
}

bool NeedsSubAlgorithm(const std::string& code) {
  return code == "AUGLAG" || code == "AUGLAG_EQ" || code == "G_MLSL" || code == "G_MLSL_LDS";
}
bool TakesSubAlgorithm(const std::string& code) {
  return code.find("MLSL") != std::string::npos || code.find("AUGLAG") != std::string::npos;
}

/// Rejects what NLopt cannot run here: unknown names, algorithms not compiled in, gradient-based
/// ones (the tuner has no gradients); a sub-algorithm must be a local LN_ one.
void CheckAlgorithm(const std::string& key, const std::string& name, bool sub_algorithm) {
  const std::string code = Code(name);
  RequireFieldText(!code.empty(), key, Quoted(name),
                   "a known NLopt algorithm (for instance GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_ESCH, "
                   "GN_MLSL_LDS, LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD)");
  const std::string long_name = nlopt_algorithm_name(static_cast<nlopt_algorithm>(AlgorithmFromName(name)));
  RequireFieldText(long_name.find("NOT COMPILED") == std::string::npos, key, Quoted(name),
                   "an algorithm compiled into this NLopt build");
  RequireFieldText(code.rfind("LD_", 0) != 0 && code.rfind("GD_", 0) != 0 &&
                       code.find("_SLSQP") == std::string::npos,
                   key, Quoted(name),
                   "a derivative-free algorithm (GN_ or LN_): the tuner provides no gradients");
  if (sub_algorithm) {
    RequireFieldText(code.rfind("LN_", 0) == 0, key, Quoted(name),
                     "a local LN_ algorithm (the sub-algorithm of MLSL or AUGLAG)");
  }
}

/// Whether NLopt's algorithm accepts an inequality constraint on n parameters.
bool AcceptsConstraints(const std::string& name, int n) {
  nlopt_opt o = nlopt_create(static_cast<nlopt_algorithm>(AlgorithmFromName(name)), static_cast<unsigned>(n));
  const nlopt_result r = nlopt_add_inequality_constraint(
      o, [](unsigned, const double*, double*, void*) { return 0.0; }, nullptr, 0.0);
  nlopt_destroy(o);
  return r >= 0;
}

/// The free parameters together: each a known gain, free once, allowed by the ties, with bounds
/// that are valid values of the gain once the ties are applied (the mapping is monotone, so every
/// point in between is then valid too).
void ValidateParameters(const std::vector<ParameterSpec>& params, const TieOptions& ties) {
  RequireFieldText(!params.empty(), "parameters", "(none)",
                   "at least one free gain: a mapping of gain name -> {lower, upper, scale}");
  std::vector<GainRef> refs;
  for (const ParameterSpec& p : params) {
    const std::optional<GainRef> ref = GainRef::Parse(p.name);
    if (!ref) {
      FailAt(p.path(), "parameters", Quoted(p.name),
             "a gain of the scenario's controller.type (" + KnownGains() +
                 "; one axis of a per-axis gain: rho11[0], rho11[1], rho11[2])");
    }
    for (size_t i = 0; i < refs.size(); ++i) {
      if (refs[i].Overlaps(*ref)) {
        FailAt(p.path(), "parameters", Quoted(p.name), "a gain free only once (it overlaps '" + params[i].name + "')");
      }
    }
    refs.push_back(*ref);
  }
  // the ties leave free neither a position gain (attitude_equals_position) nor nu (nu_is_inverse_mu)
  for (size_t i = 0; i < params.size(); ++i) {
    const std::string& field = refs[i].field;
    if (ties.attitude_equals_position && !AttitudeTwin(field).empty()) {
      FailAt(params[i].path(), "parameters", Quoted(params[i].name),
             "a gain the ties leave free (ties.attitude_equals_position sets " + field +
                 " from its attitude twin): free " + AttitudeTwin(field) + " instead");
    }
    if (ties.nu_is_inverse_mu && field == "nu") {
      FailAt(params[i].path(), "parameters", Quoted(params[i].name),
             "a gain the ties leave free (ties.nu_is_inverse_mu sets nu = 1/mu): free mu instead");
    }
  }
  const bool tied = ties.attitude_equals_position || ties.nu_is_inverse_mu;
  for (size_t i = 0; i < params.size(); ++i) {
    const ParameterSpec& p = params[i];
    p.Validate();
    for (const auto& [key, value] : {std::pair{".lower", p.lower}, {".upper", p.upper}}) {
      CandidateGains g;
      refs[i].Set(g, value);
      ApplyTies(ties, g);
      try {
        g.Validate();
      } catch (const FieldError& e) {
        FailAt(p.path() + key, p.path() + key, FormatNumber(value),
               "a valid value of " + refs[i].field + (tied ? " with the ties applied" : "") + " (" + e.what() + ")");
      }
    }
  }
}

}  // namespace

void ParameterSpec::Validate() const {
  for (const auto& [key, v] : {std::pair{".lower", lower}, {".upper", upper}}) {
    // an absent bound is NaN (kUnset): the line is then the entry's
    if (std::isnan(v)) FailAt(path(), path() + key, "(none)", "a number: lower and upper are both required");
    RequireField(std::isfinite(v), path() + key, v, "a finite bound");
  }
  RequireField(upper > lower, path() + ".upper", upper, "upper > lower = " + FormatNumber(lower));
  if (scale == Scale::kLog) RequireField(lower > 0.0, path() + ".lower", lower, "lower > 0 (scale: log)");
  if (initial) {
    RequireField(*initial >= lower && *initial <= upper, path() + ".initial", *initial,
                 "lower <= initial <= upper, [" + FormatNumber(lower) + ", " + FormatNumber(upper) + "]");
  }
}

void CostSpec::Validate() const {
  RequireFieldText(!weights.empty(), "cost.weights", "{}", "at least one metric -> weight");
  double total = 0;
  for (const auto& [name, w] : weights) {
    const std::string path = "cost.weights." + name;
    if (MetricIndex(name) < 0) {
      std::string list;
      for (const auto& m : MetricTable()) list += (list.empty() ? "" : ", ") + std::string(m.name);
      FailAt(path, "cost.weights", Quoted(name), "a metric name (known: " + list + ")");
    }
    RequireField(NonNegative(w), path, w, "weight >= 0");
    total += w;
  }
  RequireFieldText(total > 0.0, "cost.weights", "all 0", "at least one weight > 0 (the cost would be 0)");
  RequireField(divergence_penalty > 0.0 && std::isfinite(divergence_penalty), "cost.divergence_penalty",
               divergence_penalty, "divergence_penalty > 0 (finite)");
}

void InitialPerturbation::Validate() const {
  for (const auto& [key, h] : {std::pair{"position", &position}, {"velocity", &velocity},
                               {"attitude", &attitude}, {"body_rates", &body_rates}}) {
    RequireHalfWidths(*h, std::string("scenario_set.initial.") + key);
  }
}

void PlantPerturbation::Validate() const {
  const std::string p = "scenario_set.plant";
  for (const auto& [key, r] : {std::pair{".mass", mass}, {".rotor_inertia", rotor_inertia},
                               {".thrust_coefficient", thrust_coefficient},
                               {".torque_coefficient", torque_coefficient},
                               {".drag_coefficient", drag_coefficient}, {".inertia", inertia[0]},
                               {".inertia", inertia[1]}, {".inertia", inertia[2]}}) {
    RequireField(r >= 0.0 && r < 1.0, p + key, r, "0 <= relative half-width < 1");
  }
  RequireHalfWidths(wind_force, p + ".wind_force");
  RequireHalfWidths(body_torque, p + ".body_torque");
}

void ScenarioSetSpec::Validate() const {
  const int n_traj = trajectories ? static_cast<int>(trajectories->size()) : 1;
  for (int i = 0; i < (trajectories ? n_traj : 0); ++i) {
    (*trajectories)[i].Validate("scenario_set.trajectories[" + std::to_string(i) + "]");
  }
  const double instances = static_cast<double>(n_traj) * initial.count * plant.count;
  const std::string nonempty = "a non-empty scenario set (trajectories x initial.count x plant.count = " +
                               std::to_string(n_traj) + " x " + std::to_string(initial.count) + " x " +
                               std::to_string(plant.count) + " = " + FormatNumber(instances) + ")";
  RequireFieldText(n_traj > 0, "scenario_set.trajectories", "[]", nonempty);
  RequireField(initial.count >= 1, "scenario_set.initial.count", initial.count, "count >= 1, " + nonempty);
  RequireField(plant.count >= 1, "scenario_set.plant.count", plant.count, "count >= 1, " + nonempty);
  // bounded before BuildScenarioSet allocates a scenario per instance
  RequireFieldText(WithinLimit(kMaxPlants, instances), "scenario_set",
                   "trajectories x initial.count x plant.count = " + FormatNumber(instances),
                   LimitRule(kMaxPlants, "instances"));
  initial.Validate();
  plant.Validate();
}

void TmaxConstraint::Validate() const {
  if (bound_s) {
    RequireField(*bound_s > 0.0 && std::isfinite(*bound_s), "constraint.t_max", *bound_s,
                 "t_max > 0 [s] (or 'none')");
  }
  RequireField(eta > 0.0 && eta < 1.0, "constraint.eta", eta, "0 < eta < 1");
}

void StageSpec::Validate(const std::string& p) const {
  if (algorithm.empty()) {
    FailAt(p, p + ".name", "''", "a stage names its NLopt algorithm (e.g. GN_DIRECT_L, LN_BOBYQA)");
  }
  RequireField(max_evaluations > 0, p + ".max_evaluations", max_evaluations, "max_evaluations > 0");
  for (const auto& [key, v] : {std::pair{"max_time_s", max_time_s}, {"ftol_rel", ftol_rel},
                               {"ftol_abs", ftol_abs}, {"xtol_rel", xtol_rel}}) {
    RequireField(NonNegative(v), p + "." + key, v, std::string(key) + " >= 0 (0 = off)");
  }
  RequireField(initial_step >= 0.0 && initial_step <= 1.0, p + ".initial_step", initial_step,
               "0 <= initial_step <= 1 (unit coordinates; 0 = NLopt's)");
  RequireField(population >= 0, p + ".population", population, "population >= 0 (0 = NLopt's default)");
  RequireField(local_max_evaluations >= 0, p + ".local_max_evaluations", local_max_evaluations,
               "local_max_evaluations >= 0 (0 = none)");
  CheckAlgorithm(p + ".name", algorithm, false);
  const std::string code = Code(algorithm);
  RequireFieldText(!NeedsSubAlgorithm(code) || !local_algorithm.empty(), p + ".name", Quoted(algorithm),
                   "G_MLSL, G_MLSL_LDS, AUGLAG and AUGLAG_EQ need local_algorithm (e.g. LN_BOBYQA)");
  if (!local_algorithm.empty()) {
    RequireFieldText(TakesSubAlgorithm(code), p + ".local_algorithm", Quoted(local_algorithm),
                     "a stage whose algorithm takes a sub-algorithm (only MLSL and AUGLAG do; name = " +
                         Quoted(algorithm) + ")");
    CheckAlgorithm(p + ".local_algorithm", local_algorithm, true);
  }
}

void AlgorithmSpec::Validate() const {
  RequireField(max_time_s >= 0.0, "algorithm.max_time_s", max_time_s, "max_time_s >= 0 (0 = none)");
  RequireFieldText(!stages.empty(), "algorithm.stages", "[]", "at least one stage");
  for (size_t i = 0; i < stages.size(); ++i) stages[i].Validate("algorithm.stages[" + std::to_string(i) + "]");
}

void RefineSpec::Validate() const {
  RequireField(max_iterations > 0, "refine.max_iterations", max_iterations, "max_iterations > 0");
  RequireField(step > 0.0 && step <= 0.25, "refine.step", step, "0 < step <= 0.25 (unit coordinates)");
  RequireField(sample_interval_s > 0.0 && std::isfinite(sample_interval_s), "refine.sample_interval_s",
               sample_interval_s, "sample_interval_s > 0");
  RequireField(position_weight >= 0.0, "refine.position_weight", position_weight, "position_weight >= 0");
  RequireField(attitude_weight >= 0.0, "refine.attitude_weight", attitude_weight, "attitude_weight >= 0");
  RequireField(position_weight + attitude_weight > 0.0, "refine.attitude_weight", attitude_weight,
               "position_weight + attitude_weight > 0");
  RequireField(function_tolerance >= 0.0, "refine.function_tolerance", function_tolerance,
               "function_tolerance >= 0");
  RequireField(initial_trust_region_radius > 0.0 && std::isfinite(initial_trust_region_radius),
               "refine.initial_trust_region_radius", initial_trust_region_radius,
               "initial_trust_region_radius > 0");
}

void TuningSpec::Validate() const {
  ValidateParameters(parameters, ties);
  cost.Validate();
  scenario_set.Validate();
  constraint.Validate();
  algorithm.Validate();
  for (size_t i = 0; constraint.nlopt() && i < algorithm.stages.size(); ++i) {
    const std::string& name = algorithm.stages[i].algorithm;
    RequireFieldText(AcceptsConstraints(name, static_cast<int>(parameters.size())),
                     "algorithm.stages[" + std::to_string(i) + "].name", Quoted(name),
                     "an algorithm that accepts inequality constraints, as constraint.method: nlopt "
                     "needs (LN_COBYLA, GN_ISRES, GN_ORIG_DIRECT(_L), AUGLAG), or constraint.method: barrier");
  }
  refine.Validate();
}

std::vector<StageSpec> DefaultStages() {
  StageSpec global;
  global.algorithm = "GN_DIRECT_L";
  global.max_evaluations = 200;
  StageSpec local;
  local.algorithm = "LN_BOBYQA";
  local.max_evaluations = 100;
  return {global, local};
}

int AlgorithmFromName(const std::string& name) {
  std::string up;
  for (char c : name) up += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (up.rfind("NLOPT_", 0) == 0) up = up.substr(6);
  if (up.empty()) return -1;
  return static_cast<int>(nlopt_algorithm_from_string(up.c_str()));
}

// ---- the keys written differently in the file and in JSON (tuning_spec.h) ----------------------

void ParametersField(YamlReader& r, std::vector<ParameterSpec>& parameters) {
  r.Entries("parameters", parameters, &ParameterSpec::name,
            [](YamlReader& c, ParameterSpec& p) { VisitParameter(c, p); });
}
void ParametersField(JsonWriter& w, const std::vector<ParameterSpec>& parameters) {
  w.List("parameters", parameters, [](JsonWriter& c, const ParameterSpec& p) {
    c.Field("name", p.name);
    VisitParameter(c, p);
  });
}

void TrajectoriesField(YamlReader& r, std::optional<std::vector<TrajectorySpec>>& trajectories) {
  if (!r.Has("trajectories")) return;
  r.List("trajectories", trajectories.emplace(), [](YamlReader& c, TrajectorySpec& t) { VisitTrajectory(c, t); });
}
void TrajectoriesField(JsonWriter& w, const std::optional<std::vector<TrajectorySpec>>& trajectories) {
  if (!trajectories) {
    w.Field("trajectories", nullptr);
    return;
  }
  w.List("trajectories", *trajectories, [](JsonWriter& c, const TrajectorySpec& t) { VisitTrajectory(c, t); });
}

void TmaxField(YamlReader& r, std::optional<double>& bound_s) {
  try {
    r.Field("t_max", bound_s);
  } catch (const ConfigError&) {
    std::string text;  // not a number: 'none', or the error about the number
    try {
      r.Field("t_max", text);
    } catch (const ConfigError&) {
    }
    if (text != "none") throw;
    bound_s.reset();
  }
}
void TmaxField(JsonWriter& w, const std::optional<double>& bound_s) {
  w.Field("t_max", bound_s ? nlohmann::json(*bound_s) : nlohmann::json("none"));
}

TuningSpec ParseTuning(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides) {
  const ConfigDocument doc(text, file, {overrides, {}, "--tuning-set"});
  TuningSpec spec;
  spec.file = file;
  doc.Read(spec, [](YamlReader& r, TuningSpec& t) { VisitTuning(r, t); });
  doc.Check([&] { spec.Validate(); });
  for (ParameterSpec& p : spec.parameters) p.where = doc.Where(p.path());
  const bool stages_given = NodeAt(doc.root(), "algorithm.stages").IsDefined();
  for (size_t i = 0; i < spec.algorithm.stages.size(); ++i) {
    StageSpec& stage = spec.algorithm.stages[i];
    stage.where = stages_given ? doc.Where("algorithm.stages[" + std::to_string(i) + "]")
                               : file + " (default stage " + stage.algorithm + ")";
  }
  return spec;
}

TuningSpec LoadTuning(const std::string& path, const std::vector<std::string>& overrides) {
  return ParseTuning(ReadTextFile(path), path, overrides);
}

nlohmann::json TuningToJson(const TuningSpec& spec) {
  return ToJson(spec, [](JsonWriter& w, const TuningSpec& v) { VisitTuning(w, v); });
}

}  // namespace ftq::tuning
