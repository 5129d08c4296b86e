#include "ftq/tuning/parameter_space.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "ftq/format.h"
#include "ftq/yaml_fields.h"

namespace ftq::tuning {
namespace {

/// Finds a gain by its key through the core's own field lists (params.h: VisitGains,
/// VisitPidGains, VisitSe3Gains; their keys are distinct).
struct FieldFinder {
  const char* want;
  ControllerType visiting = ControllerType::kFtbnn;
  Vec3* vec = nullptr;
  double* scalar = nullptr;
  ControllerType type = ControllerType::kFtbnn;  ///< owner of the field found
  template <class V>  // Vec3 or double: the two field types of the gain blocks
  void Field(const char* key, V& v) {
    if (std::strcmp(key, want) != 0) return;
    if constexpr (std::is_same_v<V, Vec3>) vec = &v;
    else scalar = &v;
    type = visiting;
  }
};

struct NameCollector {
  std::vector<std::string> names;
  template <class V>
  void Field(const char* key, V&) { names.push_back(key); }
};

/// Position gain -> its attitude twin (TieOptions::attitude_equals_position).
constexpr std::pair<const char*, const char*> kTwins[] = {
    {"lambda11", "rho11"},    {"lambda12", "rho12"}, {"lambda21", "rho21"}, {"lambda22", "rho22"},
    {"beta_pos", "beta_att"}, {"eps2", "eps1"},      {"a_tilde", "a"}};

FieldFinder Find(CandidateGains& g, const std::string& field) {
  FieldFinder f{field.c_str()};
  VisitGains(f, g.gains);
  f.visiting = ControllerType::kPid;
  VisitPidGains(f, g.pid);
  f.visiting = ControllerType::kSe3;
  VisitSe3Gains(f, g.se3);
  return f;
}

}  // namespace

void CandidateGains::Validate() const {
  gains.Validate();
  pid.Validate();
  se3.Validate();
}

std::vector<std::string> GainNames(ControllerType type) {
  CandidateGains g;
  NameCollector c;
  switch (type) {
    case ControllerType::kFtbnn: VisitGains(c, g.gains); break;
    case ControllerType::kPid: VisitPidGains(c, g.pid); break;
    case ControllerType::kSe3: VisitSe3Gains(c, g.se3); break;
  }
  return c.names;
}

std::optional<GainRef> GainRef::Parse(const std::string& name) {
  GainRef r;
  r.field = name;
  const auto open = name.find('[');
  if (open != std::string::npos) {
    // "rho11[2]": exactly one digit 0..2 between the brackets, nothing after.
    if (name.size() != open + 3 || name[open + 2] != ']' || name[open + 1] < '0' ||
        name[open + 1] > '2') {
      return std::nullopt;
    }
    r.field = name.substr(0, open);
    r.axis = name[open + 1] - '0';
  }
  CandidateGains g;
  const FieldFinder f = Find(g, r.field);
  if (f.vec == nullptr && f.scalar == nullptr) return std::nullopt;
  r.vector = f.vec != nullptr;
  r.type = f.type;
  if (!r.vector && r.axis >= 0) return std::nullopt;
  return r;
}

double GainRef::Get(const CandidateGains& g) const {
  CandidateGains copy = g;  // the field list visits mutable references
  const FieldFinder f = Find(copy, field);
  return vector ? (*f.vec)[std::max(axis, 0)] : *f.scalar;
}

void GainRef::Set(CandidateGains& g, double value) const {
  const FieldFinder f = Find(g, field);
  if (!vector) {
    *f.scalar = value;
  } else if (axis < 0) {
    *f.vec = {value, value, value};
  } else {
    (*f.vec)[axis] = value;
  }
}

bool GainRef::Overlaps(const GainRef& o) const {
  return field == o.field && (axis < 0 || o.axis < 0 || axis == o.axis);
}

std::string AttitudeTwin(const std::string& field) {
  for (const auto& [position, attitude] : kTwins) {
    if (field == position) return attitude;
  }
  return "";
}

void ApplyTies(const TieOptions& ties, CandidateGains& c) {
  for (const auto& [position, attitude] : kTwins) {
    if (!ties.attitude_equals_position) break;
    const FieldFinder to = Find(c, position), from = Find(c, attitude);
    if (to.vec != nullptr) *to.vec = *from.vec;
    else *to.scalar = *from.scalar;
  }
  if (ties.nu_is_inverse_mu) c.gains.nu = 1.0 / c.gains.mu;
}

ParameterSpace::ParameterSpace(const TuningSpec& spec, const CandidateGains& base,
                               ControllerType type)
    : params_(spec.parameters), base_(base), ties_(spec.ties) {
  ApplyTies(ties_, base_);
  for (const ParameterSpec& p : params_) {
    const std::optional<GainRef> ref = GainRef::Parse(p.name);
    const std::string path = "parameters." + p.name;
    const std::string name = "'" + p.name + "'";
    if (!ref) throw ConfigError(p.where, path, Violation("parameters", name, "a known gain"));
    if (ref->type != type) {
      std::string names;
      for (const auto& n : GainNames(type)) names += (names.empty() ? "" : ", ") + n;
      throw ConfigError(p.where, path,
                        Violation("parameters", name,
                                  std::string("a gain of the scenario's controller.type = ") +
                                      kControllerTypeNames[static_cast<int>(type)] + " (its gains: " + names +
                                      "); " + p.name + " is a gain of controller.type = " +
                                      kControllerTypeNames[static_cast<int>(ref->type)]));
    }
    refs_.push_back(*ref);
    names_.push_back(p.name);
    double start = 0;
    if (p.initial) {
      start = *p.initial;
    } else {
      start = ref->Get(base_);
      if (ref->vector && ref->axis < 0) {
        CandidateGains copy = base_;  // the field list visits mutable references
        const Vec3 v = *Find(copy, ref->field).vec;
        if (v[0] != v[1] || v[1] != v[2]) {
          throw ConfigError(p.where, path + ".initial",
                            Violation(path + ".initial",
                                      "(none; the scenario's three axes: " + FormatNumber(v[0]) + ", " +
                                          FormatNumber(v[1]) + ", " + FormatNumber(v[2]) + ")",
                                      "one start value for the three axes: give initial, or free the axes "
                                      "one by one (" + p.name + "[0], ...)"));
        }
      }
    }
    if (!(start >= p.lower && start <= p.upper)) {
      // an explicit initial is checked with the file (ParameterSpec::Validate): this is the scenario's
      throw ConfigError(p.where, path + ".initial",
                        Violation(path + ".initial", FormatNumber(start) + " (the scenario's)",
                                  "lower <= initial <= upper, [" + FormatNumber(p.lower) + ", " +
                                      FormatNumber(p.upper) + "]: widen the bounds or give initial"));
    }
    initial_values_.push_back(start);
  }
}

std::vector<double> ParameterSpace::ToValues(const double* u) const {
  std::vector<double> v(params_.size());
  for (size_t i = 0; i < params_.size(); ++i) {
    const ParameterSpec& p = params_[i];
    const double t = std::clamp(u[i], 0.0, 1.0);
    v[i] = t >= 1.0                  ? p.upper
           : p.scale == Scale::kLog ? p.lower * std::pow(p.upper / p.lower, t)
                                    : p.lower + t * (p.upper - p.lower);
  }
  return v;
}

std::vector<double> ParameterSpace::ToUnit(const std::vector<double>& values) const {
  std::vector<double> u(params_.size());
  for (size_t i = 0; i < params_.size(); ++i) {
    const ParameterSpec& p = params_[i];
    const double t = p.scale == Scale::kLog ? std::log(values[i] / p.lower) / std::log(p.upper / p.lower)
                                            : (values[i] - p.lower) / (p.upper - p.lower);
    u[i] = std::clamp(t, 0.0, 1.0);
  }
  return u;
}

CandidateGains ParameterSpace::ToGains(const std::vector<double>& values) const {
  CandidateGains g = base_;
  for (size_t i = 0; i < refs_.size(); ++i) refs_[i].Set(g, values[i]);
  ApplyTies(ties_, g);
  return g;
}

}  // namespace ftq::tuning
