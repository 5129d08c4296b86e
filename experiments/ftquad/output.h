// Output helpers shared by every ftquad command: directories, JSON, CSV, number formatting, and
// the progress line on stderr.
#pragma once

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftq::cli {

/// Exit codes of every command.
inline constexpr int kExitOk = 0;         ///< the run completed (a diverged vehicle is a result)
inline constexpr int kExitFailure = 1;    ///< the run could not complete (I/O error, ...)
inline constexpr int kExitBadInput = 2;   ///< bad input: the message is on stderr

/// Creates the directory (and parents); throws std::runtime_error with the path on failure.
void EnsureDir(const std::filesystem::path& dir);

/// Writes `j` pretty-printed, replacing the file atomically (write to .tmp, then rename).
void WriteJson(const std::filesystem::path& path, const nlohmann::json& j);
void WriteText(const std::filesystem::path& path, const std::string& text);

/// Shortest representation that reads back to the same double ("0.1", "1e-12").
std::string FormatDouble(double x);

/// CSV file with a header; rows of doubles or preformatted cells.
class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, const std::string& header);
  void Row(const double* values, int n);
  void Row(const std::vector<std::string>& cells);
  void Flush() { out_.flush(); }

 private:
  std::ofstream out_;
  std::filesystem::path path_;
};

/// Runs the plotting script with Debian's python3 (which has python3-matplotlib), passing args.
/// Returns false (after a warning on stderr) when python3 or matplotlib is missing: figures are an
/// extra, the JSON/CSV outputs are already written.
bool RunPlotScript(const std::string& script, const std::vector<std::string>& args);

/// Directory holding the plotting scripts (FTQ_PLOT_DIR, else the source tree path baked in).
std::filesystem::path PlotDir();

/// One progress line on stderr, rewritten in place, silent when stderr is not a terminal.
class Progress {
 public:
  Progress(std::string label, long long total);
  /// done items so far; `extra` is appended (e.g. "best 1.23").
  void Update(long long done, const std::string& extra = "");
  void Finish();

 private:
  std::string label_;
  long long total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace ftq::cli
