// The fixed-time bound of Lemma 4 (SPEC §5) as a report: every intermediate constant, per subsystem.
//
// The numbers come from core (ftq/fixed_time_bound.h, ComputeFixedTimeBounds); this file only turns
// them into the JSON and the table that `ftquad bound` prints and that `ftquad verify` embeds, so that
// the two commands can never disagree.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "ftq/fixed_time_bound.h"

namespace ftq::verify {

/// {"a_mu", "a_nu", "c0", "d0", "rho_h", "rho_l", "rho_h_tilde", "T_max", "eta"}.
nlohmann::json SubsystemBoundToJson(const SubsystemBound& b);
/// {"attitude": {...}, "position": {...}}.
nlohmann::json FixedTimeBoundsToJson(const FixedTimeBounds& b);
/// A fixed-width table: one row per constant, one column per subsystem.
std::string FormatBoundTable(const FixedTimeBounds& b);

}  // namespace ftq::verify
