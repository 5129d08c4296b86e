// Number formatting for the messages of this library: core's (12 significant digits).
#pragma once

#include <string>

#include "ftq/format.h"

namespace ftq::verify::internal {

inline std::string Num(double x) { return FormatNumber(x); }

}  // namespace ftq::verify::internal
