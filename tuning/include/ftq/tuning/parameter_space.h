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

/// What a candidate sets: the gain block of every controller type (SPEC §4, §7). Only the block of
/// the scenario's controller.type is flown; the tuner's parameter names say which block they are in.
struct CandidateGains {
  Gains gains;   ///< ftbnn
  PidGains pid;
  Se3Gains se3;
  CandidateGains() = default;
  CandidateGains(const Gains& g) : gains(g) {}  // NOLINT: an ftbnn candidate
  void Validate() const;
  /// The candidate's blocks copied into an instance (or a scenario).
  template <class S>
  void ApplyTo(S& s) const {
    s.gains = gains;
    s.pid = pid;
    s.se3 = se3;
  }
  /// The gain blocks of a scenario (or an instance).
  template <class S>
  static CandidateGains Of(const S& s) {
    CandidateGains g(s.gains);
    g.pid = s.pid;
    g.se3 = s.se3;
    return g;
  }
};

/// A gain by name: a field of one controller type's gain block (the keys of VisitGains,
/// VisitPidGains, VisitSe3Gains, which are distinct) and, for per-axis gains, one axis or all three.
struct GainRef {
  std::string field;  ///< key of the block's field list: "rho11", "mu", "kp_pos", "kx", ...
  int axis = -1;      ///< 0..2, or −1 = every axis (and for the scalar gains)
  bool vector = false;  ///< the field is a Vec3
  ControllerType type = ControllerType::kFtbnn;  ///< the controller type whose block holds it

  /// Parses "rho11", "rho11[2]", "mu", "kp_att[1]"; nullopt for an unknown field, an axis on a
  /// scalar gain, or a malformed axis.
  static std::optional<GainRef> Parse(const std::string& name);
  double Get(const CandidateGains& g) const;  ///< axis −1 of a Vec3: the first axis
  void Set(CandidateGains& g, double value) const;
  /// Whether the two refer to at least one common number (rho11 and rho11[0] overlap).
  bool Overlaps(const GainRef& other) const;
};

/// Every gain name of one controller type (the fields of its block), for messages.
std::vector<std::string> GainNames(ControllerType type = ControllerType::kFtbnn);

/// The attitude twin of a position gain ("lambda21" -> "rho21", "beta_pos" -> "beta_att", "eps2" ->
/// "eps1", "a_tilde" -> "a"), "" for any other gain.
std::string AttitudeTwin(const std::string& field);
/// Applies the ties to a complete set of gains (tuning_spec.h: TieOptions; they tie ftbnn gains).
void ApplyTies(const TieOptions& ties, CandidateGains& g);

class ParameterSpace {
 public:
  /// Throws ConfigError (at the parameter's file:line) when a start value is outside its bounds,
  /// the scenario's axes differ for an all-axes parameter without `initial`, or a parameter is a
  /// gain of another controller type than `type` (the scenario's controller.type).
  ParameterSpace(const TuningSpec& spec, const CandidateGains& base,
                 ControllerType type = ControllerType::kFtbnn);

  int size() const { return static_cast<int>(params_.size()); }
  const std::vector<std::string>& names() const { return names_; }

  /// Physical values of a unit point (each u clamped to [0, 1]).
  std::vector<double> ToValues(const double* u) const;
  std::vector<double> ToValues(const std::vector<double>& u) const { return ToValues(u.data()); }
  std::vector<double> ToUnit(const std::vector<double>& values) const;
  /// The base gains with the values set and the ties applied.
  CandidateGains ToGains(const std::vector<double>& values) const;

  const std::vector<double>& initial_values() const { return initial_values_; }
  std::vector<double> initial_unit() const { return ToUnit(initial_values_); }

 private:
  std::vector<ParameterSpec> params_;
  std::vector<GainRef> refs_;
  std::vector<std::string> names_;
  std::vector<double> initial_values_;
  CandidateGains base_;
  TieOptions ties_;
};

}  // namespace ftq::tuning
