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

std::string CellText(const CsvCell& c) {
  switch (c.kind) {
    case CsvCell::Kind::kEmpty: return "";
    case CsvCell::Kind::kWhole: return std::to_string(c.whole);
    case CsvCell::Kind::kNumber: return FormatRoundTrip(c.number);
    case CsvCell::Kind::kText: return c.text;
  }
  return "";
}

std::vector<std::string> CellTexts(const std::vector<CsvCell>& row) {
  std::vector<std::string> out;
  out.reserve(row.size());
  for (const CsvCell& c : row) out.push_back(CellText(c));
  return out;
}

}  // namespace ftq
