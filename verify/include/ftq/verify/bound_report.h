// The fixed-time bounds (SPEC §5, §5a) as a report: every intermediate constant of the printed Lemma 4,
// the corrected Lemma 4 and the least upper bound T*, per subsystem.
//
// The numbers come from core (ftq/fixed_time_bound.h, ComputeFixedTimeBounds); this file only turns
// them into the JSON and the table that `ftquad bound` prints and that `ftquad verify` embeds, so that
// the two commands can never disagree.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "ftq/fixed_time_bound.h"

namespace ftq::verify {

/// Lemma 4 as printed: {"a_mu", "a_nu", "c0", "d0", "rho_h", "rho_l", "rho_h_tilde", "T_max", "eta"};
/// beside them (SPEC §5a) the corrected Lemma 4 {"rho_h_tilde_corrected", "C_switching",
/// "T_max_corrected"} and the least upper bound {"tight_a", "tight_b", "tight_m", "T_star"}.
nlohmann::json SubsystemBoundToJson(const SubsystemBound& b);
/// {"attitude": {...}, "position": {...}}.
nlohmann::json FixedTimeBoundsToJson(const FixedTimeBounds& b);
/// A fixed-width table: one row per constant, one column per subsystem, a header line per bound.
std::string FormatBoundTable(const FixedTimeBounds& b);

}  // namespace ftq::verify
