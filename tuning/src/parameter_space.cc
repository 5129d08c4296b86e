#include "ftq/tuning/parameter_space.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "ftq/yaml_fields.h"

namespace ftq::tuning {
namespace {

/// Finds a field of Gains by its key through the core's own field list (params.h: VisitGains).
struct FieldFinder {
  const char* want;
  Vec3* vec = nullptr;
  double* scalar = nullptr;
  void Field(const char* key, Vec3& v) {
    if (std::strcmp(key, want) == 0) vec = &v;
  }
  void Field(const char* key, double& v) {
    if (std::strcmp(key, want) == 0) scalar = &v;
  }
};

struct NameCollector {
  std::vector<std::string> names;
  void Field(const char* key, Vec3&) { names.push_back(key); }
  void Field(const char* key, double&) { names.push_back(key); }
};

std::string Num(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

FieldFinder Find(Gains& g, const std::string& field) {
  FieldFinder f{field.c_str()};
  VisitGains(f, g);
  return f;
}

}  // namespace

std::vector<std::string> GainNames() {
  Gains g;
  NameCollector c;
  VisitGains(c, g);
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
  Gains g;
  const FieldFinder f = Find(g, r.field);
  if (f.vec == nullptr && f.scalar == nullptr) return std::nullopt;
  r.vector = f.vec != nullptr;
  if (!r.vector && r.axis >= 0) return std::nullopt;
  return r;
}

double GainRef::Get(const Gains& g) const {
  Gains copy = g;  // the field list visits mutable references
  const FieldFinder f = Find(copy, field);
  return vector ? (*f.vec)[std::max(axis, 0)] : *f.scalar;
}

void GainRef::Set(Gains& g, double value) const {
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

void ApplyTies(const TieOptions& ties, Gains& g) {
  if (ties.attitude_equals_position) {
    g.lambda11 = g.rho11;
    g.lambda12 = g.rho12;
    g.lambda21 = g.rho21;
    g.lambda22 = g.rho22;
    g.beta_pos = g.beta_att;
    g.eps2 = g.eps1;
    g.a_tilde = g.a;
  }
  if (ties.nu_is_inverse_mu) g.nu = 1.0 / g.mu;
}

ParameterSpace::ParameterSpace(const TuningSpec& spec, const Gains& base)
    : params_(spec.parameters), base_(base), ties_(spec.ties) {
  ApplyTies(ties_, base_);
  for (const ParameterSpec& p : params_) {
    const std::optional<GainRef> ref = GainRef::Parse(p.name);
    if (!ref) throw ConfigError(p.where, "parameters." + p.name, "unknown parameter '" + p.name + "'");
    refs_.push_back(*ref);
    names_.push_back(p.name);
    double start = 0;
    if (p.initial) {
      start = *p.initial;
    } else {
      start = ref->Get(base_);
      if (ref->vector && ref->axis < 0) {
        Vec3 v{};
        for (int i = 0; i < 3; ++i) {
          GainRef axis_ref = *ref;
          axis_ref.axis = i;
          v[i] = axis_ref.Get(base_);
        }
        if (v[0] != v[1] || v[1] != v[2]) {
          throw ConfigError(p.where, "parameters." + p.name,
                            "parameters." + p.name + ": the scenario's three axes differ (" +
                                Num(v[0]) + ", " + Num(v[1]) + ", " + Num(v[2]) +
                                "); give 'initial' or free the axes one by one (" + p.name + "[0], ...)");
        }
      }
    }
    if (!(start >= p.lower && start <= p.upper)) {
      throw ConfigError(p.where, "parameters." + p.name,
                        "parameters." + p.name + ": start value " + Num(start) + " lies outside [" +
                            Num(p.lower) + ", " + Num(p.upper) + "]; widen the bounds or set 'initial'");
    }
    initial_values_.push_back(start);
  }
}

std::vector<double> ParameterSpace::ToValues(const double* u) const {
  std::vector<double> v(params_.size());
  for (size_t i = 0; i < params_.size(); ++i) {
    const ParameterSpec& p = params_[i];
    const double t = std::clamp(u[i], 0.0, 1.0);
    if (p.scale == Scale::kLog) {
      v[i] = t >= 1.0 ? p.upper : p.lower * std::pow(p.upper / p.lower, t);
    } else {
      v[i] = t >= 1.0 ? p.upper : p.lower + t * (p.upper - p.lower);
    }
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

Gains ParameterSpace::ToGains(const std::vector<double>& values) const {
  Gains g = base_;
  for (size_t i = 0; i < refs_.size(); ++i) refs_[i].Set(g, values[i]);
  ApplyTies(ties_, g);
  return g;
}

}  // namespace ftq::tuning
