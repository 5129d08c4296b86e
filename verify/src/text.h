// Number formatting for the messages of this library (12 significant digits, as core's messages).
#pragma once

#include <sstream>
#include <string>

namespace ftq::verify::internal {

inline std::string Num(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

}  // namespace ftq::verify::internal
