// Running a study and reducing its per-sample results to the numbers of report.json.
//
// RunSamples simulates any contiguous range of sample indices in chunks (Study::chunk_size) through
// ftq::SimulateBatch; since every sample is a pure function of (seed, index) and SimulateBatch is
// bit-identical for any grouping and thread count, the concatenation of ranges [0, k) and [k, n)
// equals the range [0, n) bit for bit. That is what lets the command shard ranges across MPI
// ranks (experiments/ftquad/mpi_shard.h) and still write the bytes of a single-process run.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ftq/format.h"
#include "ftq/metric_table.h"
#include "ftq/record_store.h"
#include "ftq/verify/sampler.h"
#include "ftq/statistics.h"
#include "ftq/simulate.h"

namespace ftq::robustness {

/// Threads per SimulateBatch call, cancel flag and per-chunk progress of the engine.
using RunOptions = EngineOptions;

/// Receives sample `index`'s result, in index order, as its chunk completes.
using ResultSink = std::function<void(long long index, const InstanceResult& r)>;
/// Samples [begin, end) handed to `sink` as they complete: nothing is held but the engine's chunk.
void StreamSamples(const Sampler& sampler, long long begin, long long end, const RunOptions& options,
                   const ResultSink& sink);
/// Results of samples [begin, end), in index order (result k is sample begin + k).
std::vector<InstanceResult> RunSamples(const Sampler& sampler, long long begin, long long end,
                                       const RunOptions& options = {});

/// The per-sample results of a run (ftq/record_store.h): a vector, or the checkpoint on disk.
using ResultStore = RecordStore<InstanceResult>;

/// Did sample r meet Study::success (not diverged, every bound, the required settling)?
bool Succeeded(const InstanceResult& r, const SuccessCriteria& c);

inline constexpr int kCauseCount = 5;  ///< DivergenceCause values

struct Summary {
  long long samples = 0;
  long long completed = 0;   ///< reached t_end
  long long diverged = 0;
  long long succeeded = 0;
  std::array<long long, kCauseCount> causes{};   ///< diverged samples per DivergenceCause
  Stats divergence_time;                         ///< over diverged samples [s]
  std::array<Stats, kMetricCount> metrics;       ///< over completed samples
  long long position_settled = 0, attitude_settled = 0;  ///< completed samples that settled
  /// Spearman ρ of metric m (rows 0..kMetricCount−1, over completed samples) and of the failure
  /// indicator (row kMetricCount, 1 = not Succeeded, over all samples) with each parameter column.
  std::vector<std::vector<std::optional<double>>> sensitivity;
  std::vector<long long> worst;  ///< sample indices, worst first (see Worst)
};

/// The reduction of every sample's result. `results[i]` is sample i.
Summary Summarize(const Sampler& sampler, const ResultStore& results);

/// Sample indices ordered worst first: diverged (earliest divergence first), then completed but
/// failing the success criteria, then the rest, each of the last two by Study::worst_metric
/// descending; ties by index. At most `count`.
std::vector<long long> Worst(const Sampler& sampler, const ResultStore& results, int count);

/// report.json (docs/montecarlo-reference.md). `replay_prefix` is the command line that, with
/// " --replay I --out DIR" appended, replays sample I; it must not contain anything that differs
/// between equivalent runs (output directory, rank count), so that reports compare byte for byte.
nlohmann::json ReportJson(const Sampler& sampler, const ResultStore& results,
                          const Summary& summary, const std::string& replay_prefix);

/// The replay prefix of ReportJson for a run of `ftquad montecarlo` on these inputs (an empty
/// scenario file is the built-in scenario): "ftquad montecarlo [--scenario F] --study F --seed S
/// [--set A ...]", each word shell-quoted when it is not plain.
std::string ReplayPrefix(const std::string& scenario_file, const std::string& study_file,
                         std::uint64_t seed, const std::vector<std::string>& overrides);

/// The JSON of one sample: the result record (ftq/result_record.h; replay = replay_prefix +
/// " --replay I --out replay-I", seed, index), `index`, `success`, `draws` and `truth_plant`.
nlohmann::json SampleJson(const Sampler& sampler, long long index, const InstanceResult& r,
                          const std::string& replay_prefix);

/// samples.csv: the header, and the cells of one row in header order: index, status, success (0/1),
/// cause, diverged_at, δ of every column, every metric, the two settled flags (0/1). A settling time
/// of an error that did not settle is empty (SPEC §6).
std::vector<std::string> SamplesCsvHeader(const Sampler& sampler);
std::vector<CsvCell> SamplesCsvRow(const Sampler& sampler, long long index, const InstanceResult& r);
/// The row as written: CellTexts(SamplesCsvRow(...)), numbers in their shortest round-trip form.
std::vector<std::string> SamplesCsvCells(const Sampler& sampler, long long index,
                                         const InstanceResult& r);

}  // namespace ftq::robustness
