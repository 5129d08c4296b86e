#include "ftq/verify/bound_report.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ftq::verify {

nlohmann::json SubsystemBoundToJson(const SubsystemBound& b) {
  return {{"a_mu", b.a_mu},   {"a_nu", b.a_nu},   {"c0", b.c0},
          {"d0", b.d0},       {"rho_h", b.rho_h}, {"rho_l", b.rho_l},
          {"rho_h_tilde", b.rho_h_tilde},         {"T_max", b.T_max},
          {"eta", b.eta},
          // SPEC §5a, beside the printed constants
          {"rho_h_tilde_corrected", b.rho_h_tilde_corrected},
          {"T_max_corrected", b.T_max_corrected},
          {"C_switching", b.C_switching},
          {"tight_a", b.tight_a},   {"tight_b", b.tight_b}, {"tight_m", b.tight_m},
          {"T_star", b.T_star}};
}

nlohmann::json FixedTimeBoundsToJson(const FixedTimeBounds& b) {
  return {{"attitude", SubsystemBoundToJson(b.attitude)},
          {"position", SubsystemBoundToJson(b.position)}};
}

std::string FormatBoundTable(const FixedTimeBounds& b) {
  struct Row {
    const char* name;
    const char* meaning;
    double SubsystemBound::*field;
  };
  static constexpr Row kRows[] = {
      {"a_mu", "((2mu-1)/(2mu)) 2^mu (min beta)^mu n^(1-mu)", &SubsystemBound::a_mu},
      {"c0", "((2nu-1)/(1+nu)) (1 - 2^(nu(nu-1)))", &SubsystemBound::c0},
      {"a_nu", "c0 2^nu (min beta)^nu", &SubsystemBound::a_nu},
      {"d0", "constant of C (eq. 36)", &SubsystemBound::d0},
      {"rho_h", "min(2^mu k, a_mu)", &SubsystemBound::rho_h},
      {"rho_l", "min(2^nu k, a_nu)", &SubsystemBound::rho_l},
      {"rho_h_tilde", "min(n^(1-mu) rho_h, rho_h)", &SubsystemBound::rho_h_tilde},
      {"eta", "Lemma 4's eta", &SubsystemBound::eta},
      {"T_max", "[s] 1/(eta rho_h~ (mu-1)) + 1/(eta rho_l (1-nu))", &SubsystemBound::T_max},
      {nullptr, "corrected Lemma 4 (SPEC 5a)", nullptr},
      {"rho_h_tilde_corrected", "3^(2(1-mu)) rho_h (Lemma 6 twice)", &SubsystemBound::rho_h_tilde_corrected},
      {"C_switching", "sum_j eps^(2nu) k12_j, added to C (eq. 22)", &SubsystemBound::C_switching},
      {"T_max_corrected", "[s] 1/(eta rho_h~c (mu-1)) + 1/(eta rho_l (1-nu))", &SubsystemBound::T_max_corrected},
      {nullptr, "least upper bound of Vdot <= -a V^mu - b V^nu (SPEC 5a)", nullptr},
      {"tight_a", "a = eta rho_h~c", &SubsystemBound::tight_a},
      {"tight_b", "b = eta rho_l", &SubsystemBound::tight_b},
      {"tight_m", "m = (1-nu)/(mu-nu)", &SubsystemBound::tight_m},
      {"T_star", "[s] pi/((mu-nu) sin(pi m) a^m b^(1-m))", &SubsystemBound::T_star},
  };
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-21s %16s %16s   %s\n", "constant", "attitude", "position",
                "definition (SPEC 5, Lemma 4 as printed)");
  out += line;
  for (const Row& r : kRows) {
    if (r.field == nullptr) {
      std::snprintf(line, sizeof(line), "-- %s\n", r.meaning);
    } else {
      std::snprintf(line, sizeof(line), "%-21s %16.9g %16.9g   %s\n", r.name, b.attitude.*r.field,
                    b.position.*r.field, r.meaning);
    }
    out += line;
  }
  return out;
}

FixedTimeBounds ScenarioBounds(const std::function<Scenario(const ScenarioCheck&)>& load, double eta) {
  if (!(eta > 0.0 && eta < 1.0)) {
    std::ostringstream m;
    m << "--eta " << eta << " violates 0 < eta < 1";
    throw std::invalid_argument(m.str());
  }
  FixedTimeBounds b;
  // The bound is computed inside the scenario check, so that a bound that is not a number
  // (FieldError from ComputeFixedTimeBounds) points at the line of the key that drives it.
  load([&](const Scenario& s) {
    // pid and se3 have no bound (SPEC §7); μ = ν = 1 is refused by ComputeFixedTimeBounds
    if (s.controller.type != ControllerType::kFtbnn) {
      throw FieldError("controller.type", NoBoundReason(s.controller.type, s.gains));
    }
    b = ComputeFixedTimeBounds(s.gains, eta);
  });
  return b;
}

}  // namespace ftq::verify
