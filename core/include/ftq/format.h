// Number formatting shared by every library and command.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ftq {

/// 12 significant digits, for messages ("gains.mu = 0.9 violates mu > 1").
std::string FormatNumber(double x);

/// The shortest text that reads back to the same double ("0.1", "1e-12"; "0" for ±0), for CSV
/// and journal cells that must round-trip exactly.
std::string FormatRoundTrip(double x);

/// One cell of a CSV table row (samples.csv): empty, a whole number, a number (written by
/// FormatRoundTrip) or a fixed text (a status or cause name). A table builds its rows as cells
/// once; the CSV writer prints them (CellText) and the Python module fills numpy columns from them
/// directly, with no text in between.
struct CsvCell {
  enum class Kind { kEmpty, kWhole, kNumber, kText };
  Kind kind = Kind::kEmpty;
  long long whole = 0;
  double number = 0.0;
  const char* text = "";  ///< a name with static storage

  static CsvCell Whole(long long v) { return {Kind::kWhole, v, 0.0, ""}; }
  static CsvCell Number(double x) { return {Kind::kNumber, 0, x, ""}; }
  static CsvCell Text(const char* t) { return {Kind::kText, 0, 0.0, t}; }
  /// A number, or an empty cell when absent.
  static CsvCell Maybe(const std::optional<double>& x) { return x ? Number(*x) : CsvCell{}; }
};
/// The cell as written: "" (empty), std::to_string, FormatRoundTrip, the text.
std::string CellText(const CsvCell& c);
std::vector<std::string> CellTexts(const std::vector<CsvCell>& row);

}  // namespace ftq
