// The tuning file: which gains are free, what the cost is, which scenarios it is measured on, the
// T_max constraint, the NLopt stages and the optional Ceres refinement. docs/tuning-reference.md
// documents every key; this header is the same list as C++ aggregates with their defaults, and
// one field list per struct (the Visit* templates at the bottom) that serves the reader
// (ParseTuning, via ftq::ConfigDocument), the canonical JSON (TuningToJson) and --tuning-set
// overrides. Validate() checks the rules; every message is "FILE:LINE: key = value violates rule".
// A candidate is a point of the unit box (parameter_space.h), so every NLopt algorithm sees a
// well-scaled problem whatever the units of the gains.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ftq/fixed_time_bound.h"
#include "ftq/params.h"

namespace ftq {
class YamlReader;
class JsonWriter;
}  // namespace ftq

namespace ftq::tuning {

enum class Scale { kLinear, kLog };
inline constexpr std::array<const char*, 2> kScaleNames{"linear", "log"};

/// One free parameter. `name` is a gain of SPEC §4 as in the scenario file ("rho11", "mu"): a
/// per-axis gain named alone takes one value for all three axes; "rho11[1]" frees one axis
/// (0, 1, 2 = x, y, z for position gains, φ, θ, ψ for attitude gains).
struct ParameterSpec {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  std::string name;
  double lower = kUnset;            ///< lower bound, a valid value of the gain (required)
  double upper = kUnset;            ///< upper bound, > lower, a valid value of the gain (required)
  Scale scale = Scale::kLog;        ///< log needs lower > 0
  std::optional<double> initial;    ///< start value; default: the scenario's value
  std::string where;                ///< "file:line" of the entry, for later messages
  /// The rules of one entry alone (bounds given, lower < upper, log scale, initial inside); that
  /// the name is a gain and the bounds valid values of it is TuningSpec::Validate's (it needs the
  /// ties and the other parameters).
  void Validate() const;
  std::string path() const { return "parameters." + name; }
};

struct TieOptions {
  /// Every position gain equals its attitude twin, free or not: λij = ρij, β_pos = β_att,
  /// ε2 = ε1, ã = a. Free parameters must then name the attitude twin.
  bool attitude_equals_position = false;
  /// ν = 1/μ for every candidate (ν cannot then be free; μ < 2 keeps ν > 1/2).
  bool nu_is_inverse_mu = false;
  // Every combination is valid alone; which gains may then be free is TuningSpec::Validate's.
};

/// cost = (1/N) Σ_i J_i over the N instances of the scenario set, with
///   J_i = Σ_k w_k m_k(i)                                   if instance i reached t_end,
///   J_i = P (2 − (t_div − t_0)/(t_end − t_0)) ∈ (P, 2P]     if it diverged at t_div,
/// m_k the metrics of simulate.h by their report names (cost.h: MetricTable) and P the
/// divergence penalty: finite, and larger the earlier the run diverged.
struct CostSpec {
  std::vector<std::pair<std::string, double>> weights{{"ise_position", 1.0}};  ///< w_k ≥ 0
  double divergence_penalty = 1e3;  ///< P > 0, in cost units
  void Validate() const;
};

/// Initial-state perturbations: sample k adds independent uniform draws on [−h, h] to each
/// component of the scenario's initial state (h the half-widths below). With include_nominal,
/// sample 0 is the scenario's initial state itself.
struct InitialPerturbation {
  int count = 1;               ///< samples per trajectory, ≥ 1
  bool include_nominal = true;
  Vec3 position{0, 0, 0};      ///< half-widths [m]
  Vec3 velocity{0, 0, 0};      ///< [m/s]
  Vec3 attitude{0, 0, 0};      ///< [rad]
  Vec3 body_rates{0, 0, 0};    ///< [rad/s]
  /// Half-widths >= 0 (count is the scenario set's rule: ScenarioSetSpec::Validate).
  void Validate() const;
};

/// Plant-parameter perturbations of the truth model: relative half-widths r ∈ [0, 1) scale a
/// parameter by (1 + U[−r, r]); forces and torques are absolute half-widths added to the
/// scenario's. The controller keeps the scenario's (nominal) plant as its model.
struct PlantPerturbation {
  int count = 1;               ///< samples per trajectory and initial state, ≥ 1
  bool include_nominal = true;
  double mass = 0;             ///< relative
  Vec3 inertia{0, 0, 0};       ///< relative, per axis
  double rotor_inertia = 0;    ///< relative
  double thrust_coefficient = 0;  ///< relative
  double torque_coefficient = 0;  ///< relative
  double drag_coefficient = 0;    ///< relative
  Vec3 wind_force{0, 0, 0};    ///< absolute [N]
  Vec3 body_torque{0, 0, 0};   ///< absolute [N m]
  /// Relative half-widths in [0, 1), absolute ones >= 0 (count: ScenarioSetSpec::Validate).
  void Validate() const;
};

/// Instances = trajectories × initial samples × plant samples (in that nesting order). Initial
/// sample k draws from Rng(seed, 2k), plant sample k from Rng(seed, 2k + 1).
struct ScenarioSetSpec {
  std::uint64_t seed = 1;
  std::optional<std::vector<TrajectorySpec>> trajectories;  ///< absent: the scenario's trajectory
  InitialPerturbation initial;
  PlantPerturbation plant;
  int size() const;  ///< number of instances
  /// Each trajectory valid, the set not empty (every count >= 1, the list not empty) and at most
  /// kMaxPlants instances (ftq/limits.h), the perturbations' half-widths.
  void Validate() const;
};

enum class TmaxSubsystem { kMax, kAttitude, kPosition };
inline constexpr std::array<const char*, 3> kTmaxSubsystemNames{"max", "attitude", "position"};
enum class ConstraintMethod { kBarrier, kNlopt };
inline constexpr std::array<const char*, 2> kConstraintMethodNames{"barrier", "nlopt"};

/// Optional hard constraint T ≤ bound on one of the three fixed-time bounds of SPEC §5a
/// (ftq::ComputeFixedTimeBounds): the printed T_max (default), the corrected T_max or T*.
///  barrier: an infeasible candidate is not simulated; its cost is 2P (1 + ln(T_max/bound)),
///           above every diverged cost and growing with the violation; works with any algorithm.
///  nlopt:   (T_max − bound)/bound ≤ 0 is handed to NLopt as an inequality constraint (COBYLA,
///           ISRES, ORIG_DIRECT, AUGLAG, ...); infeasible candidates are simulated.
/// Either way an infeasible candidate never becomes the best.
struct TmaxConstraint {
  std::optional<double> bound_s;  ///< [s], > 0; absent = no constraint
  TmaxSubsystem subsystem = TmaxSubsystem::kMax;
  double eta = 0.5;               ///< Lemma 4's η, in (0, 1)
  BoundKind bound = BoundKind::kPrinted;  ///< which bound is constrained (SPEC §5a)
  ConstraintMethod method = ConstraintMethod::kBarrier;
  void Validate() const;
  /// Whether NLopt gets the constraint (then every stage must accept inequality constraints).
  bool nlopt() const { return bound_s && method == ConstraintMethod::kNlopt; }
};

/// One NLopt run. Global algorithms ignore the start point; local ones start from the best point
/// found so far (the initial gains for the first stage).
struct StageSpec {
  std::string algorithm;       ///< NLopt name, e.g. GN_DIRECT_L, LN_BOBYQA (NLOPT_ optional); required
  int max_evaluations = 100;  ///< objective calls, > 0 (journal hits count: a resume retraces them)
  double max_time_s = 0;      ///< [s], 0 = none (not reproducible across resumes)
  double ftol_rel = 0, ftol_abs = 0, xtol_rel = 0;  ///< NLopt tolerances, 0 = off
  double initial_step = 0;    ///< local algorithms: first step in unit coordinates, 0 = NLopt's
  int population = 0;         ///< CRS2, ISRES, ESCH, MLSL: 0 = NLopt's default
  std::string local_algorithm;  ///< sub-algorithm of MLSL / AUGLAG (required for G_MLSL*, AUGLAG*)
  int local_max_evaluations = 0;  ///< budget of each local search, 0 = none
  std::string where;          ///< "file:line" of the stage
  /// Name given, known, compiled in and derivative-free, the sub-algorithm (needed by G_MLSL* and
  /// AUGLAG*, taken only by MLSL and AUGLAG, a local LN_ one), the budgets and tolerances. Whether
  /// it accepts constraint.method: nlopt is TuningSpec::Validate's.
  void Validate(const std::string& prefix) const;
};

/// GN_DIRECT_L for 200 evaluations, then LN_BOBYQA for 100 from its best point.
std::vector<StageSpec> DefaultStages();

struct AlgorithmSpec {
  std::uint64_t seed = 1;     ///< nlopt_srand(seed + stage index) before each stage
  double max_time_s = 0;      ///< whole run [s], 0 = none
  std::vector<StageSpec> stages = DefaultStages();
  void Validate() const;
};

/// Ceres refinement: Levenberg–Marquardt on the residual vector
///   r = ( sqrt(w_p Δt / N) (p − p_d)(t_k), sqrt(w_a Δt / N) (Θ − Θ_d)(t_k) )   k = 0, Δt, 2Δt, ...
/// of every instance (yaw error wrapped), so ½‖r‖² ≈ ½ mean_i (w_p ISE_pos + w_a ISE_att). Samples
/// after a divergence are padded with the constants max_position_error (m) and π (rad). The
/// Jacobian: refine.h.
struct RefineSpec {
  bool enabled = false;
  int max_iterations = 5;         ///< LM iterations, > 0
  double step = 1e-3;             ///< central-difference step in unit coordinates, in (0, 0.25]
  double sample_interval_s = 0.05;  ///< Δt [s], a whole multiple of the scenario's dt
  double position_weight = 1.0;   ///< w_p ≥ 0
  double attitude_weight = 1.0;   ///< w_a ≥ 0, w_p + w_a > 0
  double function_tolerance = 1e-6;  ///< Ceres' relative cost change to stop
  /// Ceres' initial trust-region radius: LM damps the Gauss–Newton step with 1/radius (Jacobi
  /// scaled). Ceres' own default 1e4 means an almost undamped first step, which the rugged cost of
  /// a long flight rejects again and again (seen on the paper flight: no accepted step in 5
  /// iterations); 1 starts between a Gauss–Newton and a short gradient step.
  double initial_trust_region_radius = 1.0;
  void Validate() const;
};

struct TuningSpec {
  std::vector<ParameterSpec> parameters;
  TieOptions ties;
  CostSpec cost;
  ScenarioSetSpec scenario_set;
  TmaxConstraint constraint;
  AlgorithmSpec algorithm;
  RefineSpec refine;
  std::string file;  ///< where it was read from
  /// Every section's rules, then those across sections: at least one free parameter, each a gain
  /// (known, free once, allowed by the ties) whose bounds are valid values with the ties applied,
  /// and under constraint.method: nlopt, stages that accept inequality constraints.
  void Validate() const;
};

/// Reads a tuning file from YAML text; `overrides` are "key.path=value" (as --set for scenarios).
/// Throws ftq::ConfigError "file:line: key = value violates rule" ("--tuning-set key: ..." for an
/// overridden key) for every rule docs/tuning-reference.md lists: unknown keys or parameters,
/// lower >= upper, a bound outside the gain's domain, an unknown or unusable NLopt algorithm, an
/// empty scenario set, ...
TuningSpec ParseTuning(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides = {});
TuningSpec LoadTuning(const std::string& path, const std::vector<std::string>& overrides = {});

/// The canonical form of a tuning file (every key, defaults filled in), as written to report.json
/// and compared on --resume.
nlohmann::json TuningToJson(const TuningSpec& spec);

/// NLopt's algorithm code for a name ("GN_DIRECT_L", "nlopt_ln_bobyqa"), or −1.
int AlgorithmFromName(const std::string& name);

// ---- field lists -------------------------------------------------------------------------------
// As params.h: a visitor V is ftq::YamlReader (reading, tuning_spec.cc) or ftq::JsonWriter (the
// canonical JSON). Three keys are written differently in the file and in JSON, each by a pair of
// overloads defined in tuning_spec.cc:
//   parameters                 file: a mapping name -> {lower, upper, scale, initial};
//                              JSON: a list of {name, lower, upper, scale, initial}
//   scenario_set.trajectories  absent = the scenario's trajectory (JSON null), or a list
//   constraint.t_max           seconds, or 'none' (JSON "none")
void ParametersField(YamlReader& r, std::vector<ParameterSpec>& parameters);
void ParametersField(JsonWriter& w, const std::vector<ParameterSpec>& parameters);
void TrajectoriesField(YamlReader& r, std::optional<std::vector<TrajectorySpec>>& trajectories);
void TrajectoriesField(JsonWriter& w, const std::optional<std::vector<TrajectorySpec>>& trajectories);
void TmaxField(YamlReader& r, std::optional<double>& bound_s);
void TmaxField(JsonWriter& w, const std::optional<double>& bound_s);

template <class V, class P> void VisitParameter(V& v, P& p) {
  v.Field("lower", p.lower);
  v.Field("upper", p.upper);
  v.Enum("scale", p.scale, kScaleNames);
  v.Field("initial", p.initial);
}

template <class V, class T> void VisitTies(V& v, T& t) {
  v.Field("attitude_equals_position", t.attitude_equals_position);
  v.Field("nu_is_inverse_mu", t.nu_is_inverse_mu);
}

template <class V, class C> void VisitCost(V& v, C& c) {
  v.Field("weights", c.weights);
  v.Field("divergence_penalty", c.divergence_penalty);
}

template <class V, class I> void VisitInitialPerturbation(V& v, I& i) {
  v.Field("count", i.count);
  v.Field("include_nominal", i.include_nominal);
  v.Field("position", i.position);
  v.Field("velocity", i.velocity);
  v.Field("attitude", i.attitude);
  v.Field("body_rates", i.body_rates);
}

template <class V, class P> void VisitPlantPerturbation(V& v, P& p) {
  v.Field("count", p.count);
  v.Field("include_nominal", p.include_nominal);
  v.Field("mass", p.mass);
  v.Field("inertia", p.inertia);
  v.Field("rotor_inertia", p.rotor_inertia);
  v.Field("thrust_coefficient", p.thrust_coefficient);
  v.Field("torque_coefficient", p.torque_coefficient);
  v.Field("drag_coefficient", p.drag_coefficient);
  v.Field("wind_force", p.wind_force);
  v.Field("body_torque", p.body_torque);
}

template <class V, class S> void VisitScenarioSet(V& v, S& s) {
  v.Field("seed", s.seed);
  TrajectoriesField(v, s.trajectories);
  v.Section("initial", [&](auto& c) { VisitInitialPerturbation(c, s.initial); });
  v.Section("plant", [&](auto& c) { VisitPlantPerturbation(c, s.plant); });
}

template <class V, class C> void VisitConstraint(V& v, C& c) {
  TmaxField(v, c.bound_s);
  v.Enum("subsystem", c.subsystem, kTmaxSubsystemNames);
  v.Field("eta", c.eta);
  v.Enum("bound", c.bound, kBoundKindNames);
  v.Enum("method", c.method, kConstraintMethodNames);
}

template <class V, class S> void VisitStage(V& v, S& s) {
  v.Field("name", s.algorithm);
  v.Field("max_evaluations", s.max_evaluations);
  v.Field("max_time_s", s.max_time_s);
  v.Field("ftol_rel", s.ftol_rel);
  v.Field("ftol_abs", s.ftol_abs);
  v.Field("xtol_rel", s.xtol_rel);
  v.Field("initial_step", s.initial_step);
  v.Field("population", s.population);
  v.Field("local_algorithm", s.local_algorithm);
  v.Field("local_max_evaluations", s.local_max_evaluations);
}

template <class V, class A> void VisitAlgorithm(V& v, A& a) {
  v.Field("seed", a.seed);
  v.Field("max_time_s", a.max_time_s);
  v.List("stages", a.stages, [](auto& w, auto& s) { VisitStage(w, s); });
}

template <class V, class R> void VisitRefine(V& v, R& r) {
  v.Field("enabled", r.enabled);
  v.Field("max_iterations", r.max_iterations);
  v.Field("step", r.step);
  v.Field("sample_interval_s", r.sample_interval_s);
  v.Field("position_weight", r.position_weight);
  v.Field("attitude_weight", r.attitude_weight);
  v.Field("function_tolerance", r.function_tolerance);
  v.Field("initial_trust_region_radius", r.initial_trust_region_radius);
}

template <class V, class T> void VisitTuning(V& v, T& t) {
  ParametersField(v, t.parameters);
  v.Section("ties", [&](auto& c) { VisitTies(c, t.ties); });
  v.Section("cost", [&](auto& c) { VisitCost(c, t.cost); });
  v.Section("scenario_set", [&](auto& c) { VisitScenarioSet(c, t.scenario_set); });
  v.Section("constraint", [&](auto& c) { VisitConstraint(c, t.constraint); });
  v.Section("algorithm", [&](auto& c) { VisitAlgorithm(c, t.algorithm); });
  v.Section("refine", [&](auto& c) { VisitRefine(c, t.refine); });
}

}  // namespace ftq::tuning
