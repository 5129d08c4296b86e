// Number formatting shared by every library and command.
#pragma once

#include <string>

namespace ftq {

/// 12 significant digits, for messages ("gains.mu = 0.9 violates mu > 1").
std::string FormatNumber(double x);

/// The shortest text that reads back to the same double ("0.1", "1e-12"; "0" for ±0), for CSV
/// and journal cells that must round-trip exactly.
std::string FormatRoundTrip(double x);

}  // namespace ftq
