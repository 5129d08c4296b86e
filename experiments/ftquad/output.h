// Output helpers shared by every ftquad command: the output directory (ftq::OutputDir), CSV,
// figures, number formatting, and the progress line on stderr.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ftq/output_files.h"
#include "output_dir.h"
#include "ftq/simulate.h"

namespace ftq::cli {

/// Exit codes of every command.
inline constexpr int kExitOk = 0;         ///< the run completed (a diverged vehicle is a result)
inline constexpr int kExitFailure = 1;    ///< the run could not complete (I/O error, ...)
inline constexpr int kExitBadInput = 2;   ///< bad input: the message is on stderr

/// This process's command line as typed (main records it), for the manifest of every run.
void SetCommandLine(int argc, char** argv);
const std::vector<std::string>& CommandLine();

/// The output directory of a command (ftq::OutputDir: locked, checked for another run's files,
/// manifest written last). `outputs` are the names the command may write, removed by --force.
/// `resume` (tune --resume) accepts the files of the run being continued.
std::unique_ptr<OutputDir> OpenOutputDir(const std::string& dir, bool force,
                                         std::vector<std::string> outputs, bool resume = false,
                                         bool can_resume = false);

/// The outputs of one flown instance, for simulate and every --replay: DIR/summary.json (its
/// result record) and DIR/trajectory.csv (its recording), with `inputs` in the manifest; then
/// prints "<what>: <status> [at t = .. s: cause]", the position errors and what it wrote.
void WriteInstanceOutputs(const std::string& dir, bool force, const std::vector<std::string>& inputs,
                          const nlohmann::json& summary, const InstanceResult& r, const Recording& recording,
                          const SimOptions& sim, const std::string& what);

/// While a guard lives, SIGINT (Ctrl-C) only raises Interrupted() (cleared when the guard is made),
/// which long jobs check at their next stopping point; the previous handler comes back when the
/// guard goes, also when an exception leaves its scope.
std::atomic<bool>& Interrupted();
class SigintGuard {
 public:
  SigintGuard();
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  void (*previous_)(int);
};

/// Adds --force ("replace the files of an earlier run in --out") to a command.
void AddForceFlag(CLI::App* cmd, bool& force);

/// A CLI11 check for an integer flag: the text must be a whole number in [lo, hi] (no wrap of -1 to
/// 2^64 - 1, no 300-digit range in the message). CLI11 prefixes the flag:
/// "--threads: threads = -1 violates 0 <= threads <= 1024".
CLI::Validator WholeNumberIn(long long lo, long long hi, const std::string& key);
/// The largest thread count a flag accepts.
inline constexpr long long kMaxThreads = 1024;

/// Shortest representation that reads back to the same double ("0.1", "1e-12").
std::string FormatDouble(double x);

/// A CSV output with a header: rows of doubles or preformatted cells, every write checked, the file
/// installed under its name only by Commit() (which records it in the directory's manifest).
class CsvWriter {
 public:
  CsvWriter(OutputDir& dir, const std::string& name, const std::string& header);
  void Row(const double* values, int n);
  void Row(const std::vector<std::string>& cells);
  void Commit() { dir_.Record(file_.Commit()); }

 private:
  OutputDir& dir_;
  AtomicFile file_;
  std::string line_;
};

/// Runs a plotting script with Debian's python3 (which has python3-matplotlib) and installs the
/// figures it makes. In `args`, "{in}" stands for the output directory (where the script reads
/// report.json, samples.csv, ...) and "{out}" for a private staging directory where it must write
/// `figures`; each figure is then checked (a PNG signature) and renamed into the output directory
/// and recorded. Returns false (after a warning on stderr) when python3 or matplotlib is missing
/// or a figure is absent: figures are an extra, the JSON/CSV outputs are already written.
bool RunPlotScript(OutputDir& dir, const std::string& script, const std::vector<std::string>& args,
                   const std::vector<std::string>& figures);

/// Directory holding the plotting scripts (FTQ_PLOT_DIR, else the source tree path baked in).
std::filesystem::path PlotDir();

/// Progress on stderr: on a terminal one line rewritten in place (every 0.2 s); otherwise (a batch
/// system's log) a full line every FTQ_PROGRESS_INTERVAL seconds (default 10) and at the end, so
/// that a long run and a hung one look different. Each line: done/total, rate, time left.
/// `already` items were done before this process started (a resumed run): the rate leaves them out.
class Progress {
 public:
  Progress(std::string label, long long total, long long already = 0);
  /// done items so far; `extra` is appended (e.g. "best 1.23").
  void Update(long long done, const std::string& extra = "");
  void Finish();

 private:
  std::string label_;
  long long total_;
  long long already_ = 0;
  bool tty_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace ftq::cli
