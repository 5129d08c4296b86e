#include "ftq/format.h"

#include <charconv>
#include <sstream>

namespace ftq {

std::string FormatNumber(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

std::string FormatRoundTrip(double x) {
  if (x == 0.0) return "0";  // no "-0" in outputs
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

}  // namespace ftq
