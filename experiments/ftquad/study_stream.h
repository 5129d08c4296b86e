// Long sample studies (montecarlo, verify): results streamed to disk as they complete, a
// checkpoint that --resume continues to the bytes of an uninterrupted run, and Ctrl-C that keeps
// what is done.
//
// DIR/samples.ckpt: one header line naming everything that determines the samples (the command's
// inputs by content, seed, sample count, record size), then the raw bytes of each per-sample
// record (trivially copyable) in index order: a RecordFile of the library (ftq/record_store.h),
// the store the Python module streams into as well. RunRounds flies the study in rounds of one chunk
// per rank; rank 0 gathers a round and appends it (flushed), so it holds one round, never the
// study. --resume checks the header, cuts a torn last record off (a kill -9 mid-write) and
// continues from the next sample. Header-only, like mpi_shard.h.
#pragma once

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "ftq/output_files.h"
#include "ftq/record_store.h"
#include "ftq/yaml_fields.h"
#include "mpi_shard.h"
#include "output.h"

namespace ftq::cli {

/// The checks of --resume on DIR/samples.ckpt before it is continued: it exists and belongs to this
/// study (its first line is `header`); ConfigError otherwise. Returns `path`.
inline std::filesystem::path ResumableCheckpoint(const std::filesystem::path& path, const std::string& header) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw ConfigError(path.string(), "--resume",
                      "--resume: nothing to continue in " + path.parent_path().string() + " (no " +
                          path.filename().string() + ": the run finished or never started)");
  }
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (line != header) {
    throw ConfigError(path.string(), "--resume",
                      path.string() + " belongs to another study (its inputs, seed or --samples "
                                      "differ); use --force to start over");
  }
  return path;
}

/// DIR/samples.ckpt: the study's records in a RecordFile (ftq/record_store.h) after the header line.
template <class Record>
class Checkpoint {
 public:
  static constexpr const char* kName = "samples.ckpt";

  /// Opens DIR/samples.ckpt: a new one (the header written), or with `resume` the one there,
  /// which must have this header (ConfigError otherwise, and when there is none).
  Checkpoint(const OutputDir& dir, const std::string& header, bool resume)
      : records_(resume ? ResumableCheckpoint(dir / kName, header) : dir / kName, header,
                 resume ? RecordBytesFile::Open::kContinue : RecordBytesFile::Open::kCreate),
        resumed_(resume) {}

  long long done() const { return records_.size(); }
  bool resumed() const { return resumed_; }

  /// Appends records (the next samples in index order), flushed to the kernel.
  void Append(const std::vector<Record>& records) {
    records_.Append(records);
    records_.Flush();
  }
  /// Syncs and closes the stream; the records stay readable.
  void Close() { records_.Close(); }
  /// The streamed records as a reduction's RecordStore: read back in blocks, never all held.
  const RecordFile<Record>& records() const { return records_; }
  /// The finished study has its outputs: the checkpoint goes.
  void Remove() { records_.Remove(); }

 private:
  RecordFile<Record> records_;
  bool resumed_ = false;
};

/// A study's run directory and checkpoint as rank 0 opened them, and the samples already done
/// (every rank knows `done` and `exit`).
template <class Record>
struct OpenedStudy {
  std::unique_ptr<OutputDir> out;                  ///< rank 0 only
  std::unique_ptr<Checkpoint<Record>> checkpoint;  ///< rank 0 only
  long long done = 0;                              ///< samples on disk (after --resume), else 0
  int exit = kExitOk;                              ///< kExitOk, or what every rank returns (rank 0 said why)
};

/// Rank 0 opens DIR (the study's `outputs` plus the checkpoint; with `resume` the checkpoint there,
/// whose first line must be `header()`), records `inputs` in the manifest, and broadcasts the
/// outcome: bad input (a foreign or missing checkpoint) is kExitBadInput, any other failure
/// kExitFailure, both said on stderr as "ftquad COMMAND: ...".
template <class Record, class Header>
OpenedStudy<Record> OpenStudy(const MpiWorld& world, const std::string& command, const std::string& dir,
                              bool force, bool resume, std::vector<std::string> outputs,
                              const std::vector<std::string>& inputs, Header&& header) {
  OpenedStudy<Record> s;
  if (world.root()) {
    try {
      outputs.push_back(Checkpoint<Record>::kName);
      s.out = OpenOutputDir(dir, force, outputs, resume, /*can_resume=*/true);
      for (const std::string& input : inputs) s.out->RecordInput(input);
      s.checkpoint = std::make_unique<Checkpoint<Record>>(*s.out, header(), resume);
      s.done = s.checkpoint->done();
      if (s.checkpoint->resumed()) std::cerr << command << ": resuming after " << s.done << " samples\n";
    } catch (const ConfigError& e) {
      std::cerr << "ftquad " << command << ": " << e.what() << '\n';
      s.exit = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "ftquad " << command << ": " << e.what() << '\n';
      s.exit = kExitFailure;
    }
  }
  s.exit = world.BroadcastFromRoot(s.exit);
  if (s.exit == kExitOk) s.done = world.BroadcastFromRoot(s.done);
  return s;
}

/// Flies samples [done, n) in rounds of `chunk` samples per rank: `work(begin, end)` returns the
/// records of [begin, end) in index order on every rank, rank 0 appends each gathered round to
/// `checkpoint` (null on the other ranks) and updates its progress line `label`. SIGINT on rank 0
/// stops every rank at the next round. Returns the samples done (< n when interrupted), or −1 when a rank
/// failed (it printed why; no rank is left waiting).
template <class Record, class Work>
long long RunRounds(const MpiWorld& world, long long n, long long done, long long chunk,
                    Checkpoint<Record>* checkpoint, const std::string& label, const std::string& command,
                    Work&& work) {
  const SigintGuard sigint;
  std::optional<Progress> progress;  // rank 0's progress line, "LABEL (K ranks)" under mpirun
  if (world.root()) {
    const std::string ranks = " (" + std::to_string(world.size()) + " ranks)";
    progress.emplace(world.size() > 1 ? label + ranks : label, n, done);
  }
  const long long round = static_cast<long long>(world.size()) * chunk;
  long long result = done;
  while (result < n) {
    if (world.BroadcastFromRoot(Interrupted().load() ? 1 : 0) != 0) break;
    const long long last = std::min(n, result + round);
    const long long first = result;
    const std::optional<std::vector<Record>> round_records = ShardAndGather<Record>(
        world, last - first, command,
        [&](const IndexRange& part) { return work(first + part.begin, first + part.end); });
    if (!round_records) {  // a rank failed (it printed why); no rank waits in the gather
      result = -1;
      break;
    }
    const std::vector<Record>& gathered = *round_records;
    bool ok = true;
    if (checkpoint) {
      try {
        checkpoint->Append(gathered);
      } catch (const std::exception& e) {
        std::cerr << "ftquad " << command << ": " << e.what() << '\n';
        ok = false;
      }
    }
    if (world.BroadcastFromRoot(ok ? 1 : 0) == 0) {
      result = -1;
      break;
    }
    result = last;
    if (progress) progress->Update(result);
  }
  if (progress) progress->Finish();
  return result;
}

/// A study stopped by Ctrl-C after `done` of `n` samples, which DIR/samples.csv holds: says so and
/// returns the exit code.
inline int StoppedEarly(const std::string& command, long long done, long long n, const OutputDir& out) {
  std::cerr << "ftquad " << command << ": interrupted after " << done << " of " << n << " samples; "
            << (out / "samples.csv").string() << " holds them; continue with --resume\n";
  return kExitFailure;
}

}  // namespace ftq::cli
