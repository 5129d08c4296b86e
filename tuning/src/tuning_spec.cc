#include "ftq/tuning/tuning_spec.h"

#include "ftq/format.h"
#include "ftq/json_fields.h"
#include "ftq/limits.h"

#include <nlopt.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <sstream>

#include "ftq/tuning/cost.h"
#include "ftq/tuning/parameter_space.h"
#include "ftq/yaml_fields.h"

namespace ftq::tuning {
namespace {

/// The child of a mapping, or nothing when the key is absent; a present null is an error.
std::optional<YAML::Node> Child(const YAML::Node& map, const std::string& key,
                                const std::string& path, const YamlSource& src) {
  if (!map || !map.IsMap()) return std::nullopt;
  const YAML::Node n = map[key];
  if (!n.IsDefined()) return std::nullopt;
  if (n.IsNull()) src.Fail(n, path, path + " has no value");
  return n;
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Reads the keys of one mapping, each with a typed reader, and rejects unknown keys.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const YamlSource& src,
          std::vector<std::string> keys)
      : node_(node), path_(std::move(path)), src_(src) {
    RequireMap(node_, path_, src_);
    CheckKeys(node_, path_, keys, src_);
  }
  std::optional<YAML::Node> Get(const std::string& key) const {
    return Child(node_, key, Join(path_, key), src_);
  }
  std::string Path(const std::string& key) const { return Join(path_, key); }
  const YamlSource& src() const { return src_; }
  const YAML::Node& node() const { return node_; }

  void Read(const std::string& key, double& v) const {
    if (const auto n = Get(key)) v = ReadDouble(*n, Path(key), src_);
  }
  void Read(const std::string& key, bool& v) const {
    if (const auto n = Get(key)) v = ReadBool(*n, Path(key), src_);
  }
  void Read(const std::string& key, Vec3& v) const {
    if (const auto n = Get(key)) v = ReadVec3(*n, Path(key), src_);
  }
  void Read(const std::string& key, std::string& v) const {
    if (const auto n = Get(key)) v = ReadString(*n, Path(key), src_);
  }
  void Read(const std::string& key, int& v) const {
    if (const auto n = Get(key)) {
      const long long x = ReadInteger(*n, Path(key), src_);
      if (x < 0 || x > 1000000000) Fail(key, Path(key) + " = " + std::to_string(x) + ": out of range");
      v = static_cast<int>(x);
    }
  }
  void Read(const std::string& key, std::uint64_t& v) const {
    if (const auto n = Get(key)) {
      const long long x = ReadInteger(*n, Path(key), src_);
      if (x < 0) Fail(key, Path(key) + " = " + std::to_string(x) + ": a seed is >= 0");
      v = static_cast<std::uint64_t>(x);
    }
  }
  template <class E, size_t N>
  void ReadEnum(const std::string& key, E& v, const std::array<const char*, N>& names) const {
    if (const auto n = Get(key)) v = ftq::ReadEnum<E>(*n, Path(key), src_, names);
  }
  /// Fails at the key's line (or the section's when the key is absent).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    const auto n = Get(key);
    src_.Fail(n ? *n : node_, Path(key), message);
  }
  /// Fails unless ok, with "path = value violates rule".
  void Require(bool ok, const std::string& key, double value, const std::string& rule) const {
    if (!ok || std::isnan(value)) {
      std::ostringstream s;
      s.precision(12);
      s << Path(key) << " = " << value << " violates " << rule;
      Fail(key, s.str());
    }
  }

 private:
  YAML::Node node_;
  std::string path_;
  const YamlSource& src_;
};

bool IsPositionTwin(const std::string& field) {
  return field.rfind("lambda", 0) == 0 || field == "beta_pos" || field == "eps2" || field == "a_tilde";
}

std::string AttitudeTwin(const std::string& field) {
  if (field.rfind("lambda", 0) == 0) return "rho" + field.substr(6);
  if (field == "beta_pos") return "beta_att";
  if (field == "eps2") return "eps1";
  return "a";
}

void ReadParameters(const YAML::Node& root, const YamlSource& src, TuningSpec& spec) {
  const auto node = Child(root, "parameters", "parameters", src);
  if (!node) src.Fail(root, "parameters", "parameters: missing (a mapping: gain name -> {lower, upper, scale})");
  if (!node->IsMap() || node->size() == 0) {
    src.Fail(*node, "parameters", "parameters = " + Describe(*node) +
                                      ": expected a non-empty mapping of gain name -> {lower, upper, scale}");
  }
  std::vector<GainRef> refs;
  for (const auto& kv : *node) {
    const std::string name = kv.first.Scalar();
    const std::string path = "parameters." + name;
    const std::optional<GainRef> ref = GainRef::Parse(name);
    if (!ref) {
      std::string list;
      for (ControllerType t : {ControllerType::kFtbnn, ControllerType::kPid, ControllerType::kSe3}) {
        list += std::string(list.empty() ? "" : "; ") + kControllerTypeNames[static_cast<int>(t)] + ": ";
        std::string names;
        for (const auto& g : GainNames(t)) names += (names.empty() ? "" : ", ") + g;
        list += names;
      }
      src.Fail(kv.first, path,
               "unknown parameter '" + name + "' (known, by controller.type: " + list +
                   "; one axis of a per-axis gain: rho11[0], rho11[1], rho11[2])");
    }
    for (size_t i = 0; i < refs.size(); ++i) {
      if (refs[i].Overlaps(*ref)) {
        src.Fail(kv.first, path, path + " overlaps parameters." + spec.parameters[i].name +
                                     ": a gain can be free only once");
      }
    }
    if (spec.ties.attitude_equals_position && IsPositionTwin(ref->field)) {
      src.Fail(kv.first, path, path + ": ties.attitude_equals_position sets " + ref->field +
                                   " from its attitude twin; free " + AttitudeTwin(ref->field) + " instead");
    }
    if (spec.ties.nu_is_inverse_mu && ref->field == "nu") {
      src.Fail(kv.first, path, path + ": ties.nu_is_inverse_mu sets nu = 1/mu; free mu instead");
    }
    const Section s(kv.second, path, src, {"lower", "upper", "scale", "initial"});
    if (!s.Get("lower") || !s.Get("upper")) {
      src.Fail(kv.second, path, path + ": needs both lower and upper");
    }
    ParameterSpec p;
    p.name = name;
    p.where = src.Where(kv.first, path);
    s.Read("lower", p.lower);
    s.Read("upper", p.upper);
    s.ReadEnum("scale", p.scale, kScaleNames);
    if (s.Get("initial")) {
      double v = 0;
      s.Read("initial", v);
      p.initial = v;
    }
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !(p.lower < p.upper)) {
      std::ostringstream m;
      m.precision(12);
      m << path << ": lower = " << p.lower << ", upper = " << p.upper << ": need lower < upper";
      s.Fail("upper", m.str());
    }
    if (p.scale == Scale::kLog) s.Require(p.lower > 0.0, "lower", p.lower, "lower > 0 (scale: log)");
    // Both bounds must be valid values of the gain (with the ties applied): the mapping is
    // monotone, so every point in between is then valid too.
    for (const char* bound : {"lower", "upper"}) {
      CandidateGains g;
      ref->Set(g, bound[0] == 'l' ? p.lower : p.upper);
      ApplyTies(spec.ties, g);
      try {
        g.Validate();
      } catch (const FieldError& e) {
        s.Fail(bound, path + "." + bound + " is not a valid value: " + e.what());
      }
    }
    if (p.initial && !(*p.initial >= p.lower && *p.initial <= p.upper)) {
      std::ostringstream m;
      m.precision(12);
      m << path << ".initial = " << *p.initial << " lies outside [" << p.lower << ", " << p.upper << "]";
      s.Fail("initial", m.str());
    }
    refs.push_back(*ref);
    spec.parameters.push_back(p);
  }
}

void ReadCost(const YAML::Node& root, const YamlSource& src, CostSpec& cost) {
  const auto node = Child(root, "cost", "cost", src);
  if (!node) return;
  const Section s(*node, "cost", src, {"weights", "divergence_penalty"});
  if (const auto w = s.Get("weights")) {
    if (!w->IsMap() || w->size() == 0) {
      src.Fail(*w, "cost.weights", "cost.weights = " + Describe(*w) +
                                       ": expected a non-empty mapping of metric -> weight");
    }
    cost.weights.clear();
    double total = 0;
    for (const auto& kv : *w) {
      const std::string name = kv.first.Scalar();
      const std::string path = "cost.weights." + name;
      if (MetricIndex(name) < 0) {
        std::string list;
        for (const MetricInfo& m : MetricTable()) list += (list.empty() ? "" : ", ") + std::string(m.name);
        src.Fail(kv.first, path, "unknown metric '" + name + "' (known: " + list + ")");
      }
      const double v = ReadDouble(kv.second, path, src);
      if (!(v >= 0.0) || !std::isfinite(v)) {
        src.Fail(kv.second, path, path + " = " + Describe(kv.second) + " violates weight >= 0");
      }
      total += v;
      cost.weights.emplace_back(name, v);
    }
    if (!(total > 0.0)) src.Fail(*w, "cost.weights", "cost.weights: every weight is 0; the cost would be 0");
  }
  s.Read("divergence_penalty", cost.divergence_penalty);
  s.Require(cost.divergence_penalty > 0.0 && std::isfinite(cost.divergence_penalty),
            "divergence_penalty", cost.divergence_penalty, "divergence_penalty > 0 (finite)");
}

void ReadScenarioSet(const YAML::Node& root, const YamlSource& src, ScenarioSetSpec& set) {
  const auto node = Child(root, "scenario_set", "scenario_set", src);
  if (!node) return;
  const Section s(*node, "scenario_set", src, {"seed", "trajectories", "initial", "plant"});
  s.Read("seed", set.seed);
  if (const auto t = s.Get("trajectories")) {
    if (!t->IsSequence()) {
      src.Fail(*t, "scenario_set.trajectories",
               "scenario_set.trajectories = " + Describe(*t) + ": expected a list of trajectory mappings");
    }
    set.trajectories.emplace();
    for (size_t i = 0; i < t->size(); ++i) {
      const std::string path = "scenario_set.trajectories[" + std::to_string(i) + "]";
      const YAML::Node item = (*t)[i];
      RequireMap(item, path, src);
      TrajectorySpec spec;
      YamlReader reader(item, path, src);
      VisitTrajectory(reader, spec);
      reader.Finish();
      try {
        spec.Validate(path);
      } catch (const FieldError& e) {
        src.Fail(item, e.path(), e.what());
      }
      set.trajectories->push_back(spec);
    }
  }
  if (const auto n = s.Get("initial")) {
    const Section i(*n, "scenario_set.initial", src,
                    {"count", "include_nominal", "position", "velocity", "attitude", "body_rates"});
    InitialPerturbation& p = set.initial;
    i.Read("count", p.count);
    i.Read("include_nominal", p.include_nominal);
    i.Read("position", p.position);
    i.Read("velocity", p.velocity);
    i.Read("attitude", p.attitude);
    i.Read("body_rates", p.body_rates);
    for (const auto& [key, v] : {std::pair{"position", &p.position}, {"velocity", &p.velocity},
                                 {"attitude", &p.attitude}, {"body_rates", &p.body_rates}}) {
      for (double x : *v) i.Require(x >= 0.0 && std::isfinite(x), key, x, "half-width >= 0");
    }
  }
  if (const auto n = s.Get("plant")) {
    const Section pl(*n, "scenario_set.plant", src,
                     {"count", "include_nominal", "mass", "inertia", "rotor_inertia",
                      "thrust_coefficient", "torque_coefficient", "drag_coefficient", "wind_force",
                      "body_torque"});
    PlantPerturbation& p = set.plant;
    pl.Read("count", p.count);
    pl.Read("include_nominal", p.include_nominal);
    pl.Read("mass", p.mass);
    pl.Read("inertia", p.inertia);
    pl.Read("rotor_inertia", p.rotor_inertia);
    pl.Read("thrust_coefficient", p.thrust_coefficient);
    pl.Read("torque_coefficient", p.torque_coefficient);
    pl.Read("drag_coefficient", p.drag_coefficient);
    pl.Read("wind_force", p.wind_force);
    pl.Read("body_torque", p.body_torque);
    const std::string rule = "0 <= relative half-width < 1";
    for (const auto& [key, v] : {std::pair{"mass", p.mass}, {"rotor_inertia", p.rotor_inertia},
                                 {"thrust_coefficient", p.thrust_coefficient},
                                 {"torque_coefficient", p.torque_coefficient},
                                 {"drag_coefficient", p.drag_coefficient}, {"inertia", p.inertia[0]},
                                 {"inertia", p.inertia[1]}, {"inertia", p.inertia[2]}}) {
      pl.Require(v >= 0.0 && v < 1.0, key, v, rule);
    }
    for (const auto& [key, v] : {std::pair{"wind_force", &p.wind_force}, {"body_torque", &p.body_torque}}) {
      for (double x : *v) pl.Require(x >= 0.0 && std::isfinite(x), key, x, "half-width >= 0");
    }
  }
  if (set.size() == 0) {
    // point at what made it empty: the empty list or the zero count
    YAML::Node culprit = *node;
    if (set.trajectories && set.trajectories->empty()) {
      culprit = *s.Get("trajectories");
    } else {
      for (const char* sub : {"initial", "plant"}) {
        const auto n = s.Get(sub);
        if (n && (*n)["count"] && (sub[0] == 'i' ? set.initial.count : set.plant.count) == 0) {
          culprit = (*n)["count"];
        }
      }
    }
    src.Fail(culprit, "scenario_set",
             "scenario_set: empty scenario set (trajectories x initial.count x plant.count = " +
                 std::to_string(set.trajectories ? set.trajectories->size() : 1) + " x " +
                 std::to_string(set.initial.count) + " x " + std::to_string(set.plant.count) + " = 0)");
  }
  // bounded before BuildScenarioSet allocates a scenario per instance
  const double instances = static_cast<double>(set.trajectories ? set.trajectories->size() : 1) *
                           set.initial.count * set.plant.count;
  if (!WithinLimit(kMaxPlants, instances)) {
    src.Fail(*node, "scenario_set",
             "scenario_set: trajectories x initial.count x plant.count = " + FormatNumber(instances) +
                 " violates " + LimitRule(kMaxPlants, "instances"));
  }
}

void ReadConstraint(const YAML::Node& root, const YamlSource& src, TmaxConstraint& c) {
  const auto node = Child(root, "constraint", "constraint", src);
  if (!node) return;
  const Section s(*node, "constraint", src, {"t_max", "subsystem", "eta", "bound", "method"});
  if (const auto t = s.Get("t_max")) {
    if (t->IsScalar() && t->Scalar() == "none") {
      c.bound_s.reset();
    } else {
      const double b = ReadDouble(*t, "constraint.t_max", src);
      s.Require(b > 0.0 && std::isfinite(b), "t_max", b, "t_max > 0 [s] (or 'none')");
      c.bound_s = b;
    }
  }
  s.ReadEnum("subsystem", c.subsystem, kTmaxSubsystemNames);
  s.Read("eta", c.eta);
  s.Require(c.eta > 0.0 && c.eta < 1.0, "eta", c.eta, "0 < eta < 1");
  s.ReadEnum("bound", c.bound, kBoundKindNames);
  s.ReadEnum("method", c.method, kConstraintMethodNames);
}

/// Rejects what NLopt cannot run here: unknown names, algorithms not compiled in, gradient-based
/// ones (the tuner has no gradients), and constraints an algorithm does not accept.
void CheckAlgorithm(const Section& s, const std::string& key, const std::string& name, int n,
                    bool needs_constraint, bool is_local) {
  const int a = AlgorithmFromName(name);
  if (a < 0) {
    s.Fail(key, s.Path(key) + " = '" + name +
                    "': unknown NLopt algorithm (for instance GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, "
                    "GN_ESCH, GN_MLSL_LDS, LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD)");
  }
  const std::string code = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
  const std::string long_name = nlopt_algorithm_name(static_cast<nlopt_algorithm>(a));
  if (long_name.find("NOT COMPILED") != std::string::npos) {
    s.Fail(key, s.Path(key) + " = '" + name + "': not compiled into this NLopt build");
  }
  if (code.rfind("LD_", 0) == 0 || code.rfind("GD_", 0) == 0 || code.find("_SLSQP") != std::string::npos) {
    s.Fail(key, s.Path(key) + " = '" + name +
                    "': needs gradients, which the tuner does not provide; use a GN_ or LN_ algorithm");
  }
  if (is_local && code.rfind("LN_", 0) != 0) {
    s.Fail(key, s.Path(key) + " = '" + name + "': the sub-algorithm must be a local LN_ algorithm");
  }
  if (needs_constraint) {
    nlopt_opt o = nlopt_create(static_cast<nlopt_algorithm>(a), static_cast<unsigned>(n));
    const nlopt_result r = nlopt_add_inequality_constraint(
        o, [](unsigned, const double*, double*, void*) { return 0.0; }, nullptr, 0.0);
    nlopt_destroy(o);
    if (r < 0) {
      s.Fail(key, s.Path(key) + " = '" + name +
                      "' does not accept inequality constraints (constraint.method: nlopt); use "
                      "LN_COBYLA, GN_ISRES, GN_ORIG_DIRECT(_L), AUGLAG or constraint.method: barrier");
    }
  }
}

bool NeedsSubAlgorithm(const std::string& code) {
  return code == "AUGLAG" || code == "AUGLAG_EQ" || code == "G_MLSL" || code == "G_MLSL_LDS";
}
bool TakesSubAlgorithm(const std::string& code) {
  return NeedsSubAlgorithm(code) || code.find("MLSL") != std::string::npos ||
         code.find("AUGLAG") != std::string::npos;
}

void ReadAlgorithm(const YAML::Node& root, const YamlSource& src, TuningSpec& spec) {
  const auto node = Child(root, "algorithm", "algorithm", src);
  AlgorithmSpec& alg = spec.algorithm;
  const int n = static_cast<int>(spec.parameters.size());
  const bool nlopt_constraint =
      spec.constraint.bound_s && spec.constraint.method == ConstraintMethod::kNlopt;
  if (node) {
    const Section s(*node, "algorithm", src, {"seed", "max_time_s", "stages"});
    s.Read("seed", alg.seed);
    s.Read("max_time_s", alg.max_time_s);
    s.Require(alg.max_time_s >= 0.0, "max_time_s", alg.max_time_s, "max_time_s >= 0 (0 = none)");
    if (const auto st = s.Get("stages")) {
      if (!st->IsSequence() || st->size() == 0) {
        src.Fail(*st, "algorithm.stages", "algorithm.stages = " + Describe(*st) +
                                              ": expected a non-empty list of stages");
      }
      alg.stages.clear();
      for (size_t i = 0; i < st->size(); ++i) {
        const std::string path = "algorithm.stages[" + std::to_string(i) + "]";
        const Section g((*st)[i], path, src,
                        {"name", "max_evaluations", "max_time_s", "ftol_rel", "ftol_abs", "xtol_rel",
                         "initial_step", "population", "local_algorithm", "local_max_evaluations"});
        StageSpec stage;
        stage.where = src.Where((*st)[i], path);
        if (!g.Get("name")) src.Fail((*st)[i], path + ".name", path + ": needs a name (an NLopt algorithm)");
        g.Read("name", stage.algorithm);
        g.Read("max_evaluations", stage.max_evaluations);
        g.Read("max_time_s", stage.max_time_s);
        g.Read("ftol_rel", stage.ftol_rel);
        g.Read("ftol_abs", stage.ftol_abs);
        g.Read("xtol_rel", stage.xtol_rel);
        g.Read("initial_step", stage.initial_step);
        g.Read("population", stage.population);
        g.Read("local_algorithm", stage.local_algorithm);
        g.Read("local_max_evaluations", stage.local_max_evaluations);
        g.Require(stage.max_evaluations > 0, "max_evaluations", stage.max_evaluations, "max_evaluations > 0");
        for (const auto& [key, v] : {std::pair{"max_time_s", stage.max_time_s}, {"ftol_rel", stage.ftol_rel},
                                     {"ftol_abs", stage.ftol_abs}, {"xtol_rel", stage.xtol_rel}}) {
          g.Require(v >= 0.0 && std::isfinite(v), key, v, std::string(key) + " >= 0 (0 = off)");
        }
        g.Require(stage.initial_step >= 0.0 && stage.initial_step <= 1.0, "initial_step",
                  stage.initial_step, "0 <= initial_step <= 1 (unit coordinates; 0 = NLopt's)");
        CheckAlgorithm(g, "name", stage.algorithm, n, nlopt_constraint, false);
        const std::string code = nlopt_algorithm_to_string(
            static_cast<nlopt_algorithm>(AlgorithmFromName(stage.algorithm)));
        if (NeedsSubAlgorithm(code) && stage.local_algorithm.empty()) {
          g.Fail("name", path + ".name = '" + stage.algorithm +
                             "' needs local_algorithm (e.g. LN_BOBYQA)");
        }
        if (!stage.local_algorithm.empty()) {
          if (!TakesSubAlgorithm(code)) {
            g.Fail("local_algorithm", path + ".local_algorithm: '" + stage.algorithm +
                                          "' takes no sub-algorithm (only MLSL and AUGLAG do)");
          }
          CheckAlgorithm(g, "local_algorithm", stage.local_algorithm, n, false, true);
        }
        alg.stages.push_back(stage);
      }
    }
  }
  for (StageSpec& stage : alg.stages) {
    if (stage.where.empty()) stage.where = spec.file + " (default stage " + stage.algorithm + ")";
  }
}

void ReadRefine(const YAML::Node& root, const YamlSource& src, RefineSpec& r) {
  const auto node = Child(root, "refine", "refine", src);
  if (!node) return;
  const Section s(*node, "refine", src,
                  {"enabled", "max_iterations", "step", "sample_interval_s", "position_weight",
                   "attitude_weight", "function_tolerance", "initial_trust_region_radius"});
  s.Read("enabled", r.enabled);
  s.Read("max_iterations", r.max_iterations);
  s.Read("step", r.step);
  s.Read("sample_interval_s", r.sample_interval_s);
  s.Read("position_weight", r.position_weight);
  s.Read("attitude_weight", r.attitude_weight);
  s.Read("function_tolerance", r.function_tolerance);
  s.Read("initial_trust_region_radius", r.initial_trust_region_radius);
  s.Require(r.max_iterations > 0, "max_iterations", r.max_iterations, "max_iterations > 0");
  s.Require(r.step > 0.0 && r.step <= 0.25, "step", r.step, "0 < step <= 0.25 (unit coordinates)");
  s.Require(r.sample_interval_s > 0.0 && std::isfinite(r.sample_interval_s), "sample_interval_s",
            r.sample_interval_s, "sample_interval_s > 0");
  s.Require(r.position_weight >= 0.0, "position_weight", r.position_weight, "position_weight >= 0");
  s.Require(r.attitude_weight >= 0.0, "attitude_weight", r.attitude_weight, "attitude_weight >= 0");
  s.Require(r.position_weight + r.attitude_weight > 0.0, "attitude_weight", r.attitude_weight,
            "position_weight + attitude_weight > 0");
  s.Require(r.function_tolerance >= 0.0, "function_tolerance", r.function_tolerance,
            "function_tolerance >= 0");
  s.Require(r.initial_trust_region_radius > 0.0 && std::isfinite(r.initial_trust_region_radius),
            "initial_trust_region_radius", r.initial_trust_region_radius, "initial_trust_region_radius > 0");
}

}  // namespace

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

namespace {

TuningSpec ParseRoot(YAML::Node root, const std::string& file, const std::vector<std::string>& overrides) {
  YamlSource src{file, {}, "--tuning-set"};
  RequireMap(root, "", src);
  for (const auto& o : overrides) ApplyOverride(root, o, src);
  CheckKeys(root, "", {"parameters", "ties", "cost", "scenario_set", "constraint", "algorithm", "refine"},
            src);
  TuningSpec spec;
  spec.file = file;
  if (const auto t = Child(root, "ties", "ties", src)) {
    const Section s(*t, "ties", src, {"attitude_equals_position", "nu_is_inverse_mu"});
    s.Read("attitude_equals_position", spec.ties.attitude_equals_position);
    s.Read("nu_is_inverse_mu", spec.ties.nu_is_inverse_mu);
  }
  ReadParameters(root, src, spec);
  ReadCost(root, src, spec.cost);
  ReadScenarioSet(root, src, spec.scenario_set);
  ReadConstraint(root, src, spec.constraint);
  ReadAlgorithm(root, src, spec);
  ReadRefine(root, src, spec.refine);
  return spec;
}

}  // namespace

TuningSpec ParseTuning(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides) {
  return ParseRoot(LoadYamlText(text, file), file, overrides);
}

TuningSpec LoadTuning(const std::string& path, const std::vector<std::string>& overrides) {
  return ParseRoot(LoadYamlFile(path), path, overrides);
}

nlohmann::json TuningToJson(const TuningSpec& spec) {
  using nlohmann::json;
  json params = json::array();
  for (const ParameterSpec& p : spec.parameters) {
    json j{{"name", p.name}, {"lower", p.lower}, {"upper", p.upper},
           {"scale", kScaleNames[static_cast<int>(p.scale)]}};
    j["initial"] = p.initial ? json(*p.initial) : json(nullptr);
    params.push_back(j);
  }
  json weights = json::object();
  for (const auto& [name, w] : spec.cost.weights) weights[name] = w;
  const ScenarioSetSpec& set = spec.scenario_set;
  json trajectories = nullptr;
  if (set.trajectories) {
    trajectories = json::array();
    for (const TrajectorySpec& t : *set.trajectories) {  // through the field list that reads them
      json j = json::object();
      JsonWriter w(j);
      VisitTrajectory(w, t);
      trajectories.push_back(j);
    }
  }
  const InitialPerturbation& ip = set.initial;
  const PlantPerturbation& pp = set.plant;
  json stages = json::array();
  for (const StageSpec& s : spec.algorithm.stages) {
    stages.push_back({{"name", s.algorithm},
                      {"max_evaluations", s.max_evaluations},
                      {"max_time_s", s.max_time_s},
                      {"ftol_rel", s.ftol_rel},
                      {"ftol_abs", s.ftol_abs},
                      {"xtol_rel", s.xtol_rel},
                      {"initial_step", s.initial_step},
                      {"population", s.population},
                      {"local_algorithm", s.local_algorithm},
                      {"local_max_evaluations", s.local_max_evaluations}});
  }
  const RefineSpec& r = spec.refine;
  return {
      {"parameters", params},
      {"ties",
       {{"attitude_equals_position", spec.ties.attitude_equals_position},
        {"nu_is_inverse_mu", spec.ties.nu_is_inverse_mu}}},
      {"cost", {{"weights", weights}, {"divergence_penalty", spec.cost.divergence_penalty}}},
      {"scenario_set",
       {{"seed", set.seed},
        {"trajectories", trajectories},
        {"initial",
         {{"count", ip.count},
          {"include_nominal", ip.include_nominal},
          {"position", ip.position},
          {"velocity", ip.velocity},
          {"attitude", ip.attitude},
          {"body_rates", ip.body_rates}}},
        {"plant",
         {{"count", pp.count},
          {"include_nominal", pp.include_nominal},
          {"mass", pp.mass},
          {"inertia", pp.inertia},
          {"rotor_inertia", pp.rotor_inertia},
          {"thrust_coefficient", pp.thrust_coefficient},
          {"torque_coefficient", pp.torque_coefficient},
          {"drag_coefficient", pp.drag_coefficient},
          {"wind_force", pp.wind_force},
          {"body_torque", pp.body_torque}}}}},
      {"constraint",
       {{"t_max", spec.constraint.bound_s ? json(*spec.constraint.bound_s) : json("none")},
        {"subsystem", kTmaxSubsystemNames[static_cast<int>(spec.constraint.subsystem)]},
        {"eta", spec.constraint.eta},
        {"bound", kBoundKindNames[static_cast<int>(spec.constraint.bound)]},
        {"method", kConstraintMethodNames[static_cast<int>(spec.constraint.method)]}}},
      {"algorithm",
       {{"seed", spec.algorithm.seed}, {"max_time_s", spec.algorithm.max_time_s}, {"stages", stages}}},
      {"refine",
       {{"enabled", r.enabled},
        {"max_iterations", r.max_iterations},
        {"step", r.step},
        {"sample_interval_s", r.sample_interval_s},
        {"position_weight", r.position_weight},
        {"attitude_weight", r.attitude_weight},
        {"function_tolerance", r.function_tolerance},
        {"initial_trust_region_radius", r.initial_trust_region_radius}}},
  };
}

}  // namespace ftq::tuning
