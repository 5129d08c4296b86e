#include "ftq/verify/bound_report.h"

#include <cstdio>

namespace ftq::verify {

nlohmann::json SubsystemBoundToJson(const SubsystemBound& b) {
  return {{"a_mu", b.a_mu},   {"a_nu", b.a_nu},   {"c0", b.c0},
          {"d0", b.d0},       {"rho_h", b.rho_h}, {"rho_l", b.rho_l},
          {"rho_h_tilde", b.rho_h_tilde},         {"T_max", b.T_max},
          {"eta", b.eta}};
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
  };
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-12s %16s %16s   %s\n", "constant", "attitude", "position",
                "definition (SPEC 5)");
  out += line;
  for (const Row& r : kRows) {
    std::snprintf(line, sizeof(line), "%-12s %16.9g %16.9g   %s\n", r.name, b.attitude.*r.field,
                  b.position.*r.field, r.meaning);
    out += line;
  }
  return out;
}

}  // namespace ftq::verify
