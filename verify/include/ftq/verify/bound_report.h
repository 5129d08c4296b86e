// The fixed-time bounds (SPEC §5, §5a) as a report: every intermediate constant of the printed Lemma 4,
// the corrected Lemma 4 and the least upper bound T*, per subsystem.
//
// The numbers come from core (ftq/fixed_time_bound.h, ComputeFixedTimeBounds); this file only turns
// them into the JSON and the table that `ftquad bound` prints and that `ftquad verify` embeds, so that
// the two commands can never disagree.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

#include "ftq/fixed_time_bound.h"
#include "ftq/scenario_io.h"

namespace ftq::verify {

/// Lemma 4 as printed: {"a_mu", "a_nu", "c0", "d0", "rho_h", "rho_l", "rho_h_tilde", "T_max", "eta"};
/// beside them (SPEC §5a) the corrected Lemma 4 {"rho_h_tilde_corrected", "C_switching",
/// "T_max_corrected"} and the least upper bound {"tight_a", "tight_b", "tight_m", "T_star"}.
nlohmann::json SubsystemBoundToJson(const SubsystemBound& b);
/// {"attitude": {...}, "position": {...}}.
nlohmann::json FixedTimeBoundsToJson(const FixedTimeBounds& b);
/// A fixed-width table: one row per constant, one column per subsystem, a header line per bound.
std::string FormatBoundTable(const FixedTimeBounds& b);

/// What `ftquad bound` reports for a scenario: its bounds at Lemma 4's η. `load(check)` reads the
/// scenario with `check` (ParseScenario's ScenarioCheck), so a bound that is not a finite number
/// is a ConfigError at the line (or --set) of its key. Throws std::invalid_argument ("--eta 1.5
/// violates 0 < eta < 1") for η outside (0, 1).
FixedTimeBounds ScenarioBounds(const std::function<Scenario(const ScenarioCheck&)>& load, double eta);

}  // namespace ftq::verify
