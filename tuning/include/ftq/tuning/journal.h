// The run journal DIR/history.csv: one row per simulated candidate, appended and flushed before the
// optimiser sees the cost, so a killed run loses at most the evaluation in flight. --resume reads
// it back and answers every candidate already in it without simulating: the lookup key is the
// parameter cells exactly as written, in the shortest form that reads back to the same double, so
// a resumed, deterministically seeded optimiser that retraces the same points finds them.
//
// Columns: evaluation, stage, elapsed_s, cost, status, diverged, first_divergence_s, t_max_s,
// one column per free parameter (by name), then mean_<metric> for every metric of MetricTable.
//
// The refinement also needs the residual vector of a point; those go to DIR/residuals.bin
// (records: u32 key length, key bytes, u64 count, count doubles), read back the same way. A record
// whose sizes exceed what the file holds, or kMaxResidualKey / kMaxResiduals, is corrupt: the resume
// stops with the offset rather than allocate what a damaged length asks for.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "ftq/output_files.h"
#include "ftq/tuning/cost.h"

namespace ftq::tuning {

/// Shortest decimal text that reads back to the same double ("0.1", "21", "1e-12"); never "-0".
std::string RoundTrip(double x);

struct JournalEntry {
  long long evaluation = 0;  ///< 1-based row number
  std::string stage;         ///< "initial", the NLopt algorithm of the stage, or "refine"
  double elapsed_s = 0;      ///< wall time since the run started, summed over resumes
  std::vector<double> values;  ///< free parameters, in the order of ParameterSpace::names
  CandidateResult result;    ///< without residuals and message
  std::string key;           ///< the parameter cells joined by ','
};

/// Bounds on a residuals.bin record (far above any real one: a key is the parameter cells of at most
/// a few dozen parameters; residuals are samples x instances x 6).
inline constexpr std::uint32_t kMaxResidualKey = 1u << 16;
inline constexpr std::uint64_t kMaxResiduals = 1ull << 28;

class Journal {
 public:
  /// Opens DIR/history.csv. A new run refuses an existing journal (pass resume); a resume reads it,
  /// checks its header against `parameter_names`, and drops a last line cut short by a kill.
  /// Throws std::runtime_error with the path and line for anything else.
  Journal(const std::filesystem::path& dir, const std::vector<std::string>& parameter_names,
          bool resume);

  static std::string Key(const std::vector<double>& values);
  std::string Header() const;

  const JournalEntry* Find(const std::string& key) const;
  /// Numbers the entry, writes and flushes its row; returns the stored entry.
  const JournalEntry& Append(JournalEntry entry);
  const std::vector<JournalEntry>& entries() const { return entries_; }
  /// elapsed_s of the last row read on resume (0 for a new run).
  double elapsed_offset() const { return elapsed_offset_; }

  const std::vector<double>* FindResiduals(const std::string& key) const;
  void AppendResiduals(const std::string& key, const std::vector<double>& residuals);

 private:
  void ReadHistory();
  void ReadResiduals();

  std::filesystem::path path_, residual_path_;
  std::vector<std::string> names_;
  std::vector<JournalEntry> entries_;
  std::unordered_map<std::string, size_t> index_;
  std::unordered_map<std::string, std::vector<double>> residuals_;
  std::unique_ptr<AppendFile> out_, residual_out_;  ///< every write checked (OutputError)
  double elapsed_offset_ = 0;
};

}  // namespace ftq::tuning
