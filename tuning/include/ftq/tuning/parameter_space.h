// The search space: free parameters by name, their bounds and scales, and the ties that complete a
// candidate's gains (tuning_spec.h). The optimisers work in the unit box u ∈ [0, 1]^p:
//   linear:  value = lower + u (upper − lower),      u = (value − lower)/(upper − lower)
//   log:     value = lower (upper/lower)^u,          u = ln(value/lower)/ln(upper/lower)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ftq/params.h"
#include "ftq/tuning/tuning_spec.h"

namespace ftq::tuning {

/// A gain of SPEC §4 by name: a field of ftq::Gains and, for per-axis gains, one axis or all three.
struct GainRef {
  std::string field;  ///< key of VisitGains: "rho11", "mu", ...
  int axis = -1;      ///< 0..2, or −1 = every axis (and for the scalar gains)
  bool vector = false;  ///< the field is a Vec3

  /// Parses "rho11", "rho11[2]", "mu"; nullopt for an unknown field, an axis on a scalar gain,
  /// or a malformed axis.
  static std::optional<GainRef> Parse(const std::string& name);
  double Get(const Gains& g) const;  ///< axis −1 of a Vec3: the first axis
  void Set(Gains& g, double value) const;
  /// Whether the two refer to at least one common number (rho11 and rho11[0] overlap).
  bool Overlaps(const GainRef& other) const;
};

/// Every gain name GainRef::Parse knows (the fields of VisitGains), for messages.
std::vector<std::string> GainNames();

/// Applies the ties to a complete set of gains (tuning_spec.h: TieOptions).
void ApplyTies(const TieOptions& ties, Gains& g);

class ParameterSpace {
 public:
  /// Throws ConfigError (at the parameter's file:line) when a start value is outside its bounds or
  /// the scenario's axes differ for an all-axes parameter without `initial`.
  ParameterSpace(const TuningSpec& spec, const Gains& base);

  int size() const { return static_cast<int>(params_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<ParameterSpec>& specs() const { return params_; }

  /// Physical values of a unit point (each u clamped to [0, 1]).
  std::vector<double> ToValues(const double* u) const;
  std::vector<double> ToValues(const std::vector<double>& u) const { return ToValues(u.data()); }
  std::vector<double> ToUnit(const std::vector<double>& values) const;
  /// The base gains with the values set and the ties applied.
  Gains ToGains(const std::vector<double>& values) const;

  const std::vector<double>& initial_values() const { return initial_values_; }
  std::vector<double> initial_unit() const { return ToUnit(initial_values_); }

 private:
  std::vector<ParameterSpec> params_;
  std::vector<GainRef> refs_;
  std::vector<std::string> names_;
  std::vector<double> initial_values_;
  Gains base_;
  TieOptions ties_;
};

}  // namespace ftq::tuning
