// Long sample studies (montecarlo, verify): results streamed to disk as they complete, a
// checkpoint that --resume continues to the bytes of an uninterrupted run, and Ctrl-C that keeps
// what is done.
//
// DIR/samples.ckpt: one header line naming everything that determines the samples (the command's
// inputs by content, seed, sample count, record size), then the raw bytes of each per-sample
// record (trivially copyable) in index order. RunRounds flies the study in rounds of one chunk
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
#include <string>
#include <type_traits>
#include <vector>

#include "ftq/output_files.h"
#include "ftq/record_store.h"
#include "ftq/yaml_fields.h"
#include "mpi_shard.h"
#include "output.h"

namespace ftq::cli {

inline std::atomic<bool>& StudyInterrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}
inline void OnStudyInterrupt(int) { StudyInterrupted().store(true); }

template <class Record>
class Checkpoint {
  static_assert(std::is_trivially_copyable_v<Record>, "checkpoint records are stored as bytes");

 public:
  static constexpr const char* kName = "samples.ckpt";
  static constexpr size_t kBytes = sizeof(Record);

  /// Opens DIR/samples.ckpt: a new one (the header written), or with `resume` the one there,
  /// which must have this header (ConfigError otherwise, and when there is none).
  Checkpoint(const OutputDir& dir, std::string header, bool resume)
      : path_(dir / kName), header_(std::move(header)) {
    if (resume) done_ = ResumePoint();
    file_ = std::make_unique<AppendFile>(path_, /*truncate=*/!resume);
    if (!resume) file_->Line(header_);
    file_->Flush();
  }

  long long done() const { return done_; }
  bool resumed() const { return resumed_; }

  /// Appends records (the next samples in index order) and hands them to the kernel.
  void Append(const std::vector<Record>& records) {
    for (const Record& r : records) file_->Write({reinterpret_cast<const char*>(&r), kBytes});
    file_->Flush();
    done_ += static_cast<long long>(records.size());
  }
  /// Syncs and closes the stream; the records stay readable.
  void Close() {
    if (file_) file_->Close();
    file_.reset();
  }
  /// Records [first, first + count) read back.
  void Read(long long first, long long count, Record* out) const {
    std::ifstream in(path_, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(Offset() + static_cast<std::uint64_t>(first) * kBytes));
    in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(count * kBytes));
    if (!in) {
      throw OutputError(path_, "cannot read records " + std::to_string(first) + ".." +
                                   std::to_string(first + count) + " back");
    }
  }
  /// f(index, record) for every record, read in blocks.
  void ForEach(const std::function<void(long long, const Record&)>& f) const {
    constexpr long long kBlock = 4096;
    std::vector<Record> block;
    for (long long first = 0; first < done_; first += kBlock) {
      block.resize(static_cast<size_t>(std::min(kBlock, done_ - first)));
      Read(first, static_cast<long long>(block.size()), block.data());
      for (size_t k = 0; k < block.size(); ++k) f(first + static_cast<long long>(k), block[k]);
    }
  }
  /// The finished study has its outputs: the checkpoint goes.
  void Remove() {
    Close();
    std::filesystem::remove(path_);
  }

 private:
  std::uint64_t Offset() const { return header_.size() + 1; }

  long long ResumePoint() {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) {
      throw ConfigError(path_.string(), "--resume",
                        "--resume: nothing to continue in " + path_.parent_path().string() +
                            " (no " + kName + ": the run finished or never started)");
    }
    std::ifstream in(path_, std::ios::binary);
    std::string line;
    std::getline(in, line);
    if (line != header_) {
      throw ConfigError(path_.string(), "--resume",
                        path_.string() + " belongs to another study (its inputs, seed or --samples "
                                         "differ); use --force to start over");
    }
    in.close();
    const std::uint64_t size = std::filesystem::file_size(path_);
    const long long done = size > Offset() ? static_cast<long long>((size - Offset()) / kBytes) : 0;
    std::filesystem::resize_file(path_, Offset() + static_cast<std::uint64_t>(done) * kBytes);
    resumed_ = true;
    return done;
  }

  std::filesystem::path path_;
  std::string header_;
  std::unique_ptr<AppendFile> file_;
  long long done_ = 0;
  bool resumed_ = false;
};

/// The streamed records as a reduction's RecordStore: read back in blocks, never all held.
template <class Record>
class CheckpointRecords : public RecordStore<Record> {
 public:
  explicit CheckpointRecords(const Checkpoint<Record>& c) : c_(c) {}
  long long size() const override { return c_.done(); }
  Record At(long long i) const override {
    Record r;
    c_.Read(i, 1, &r);
    return r;
  }
  void ForEach(const std::function<void(long long, const Record&)>& f) const override { c_.ForEach(f); }

 private:
  const Checkpoint<Record>& c_;
};

/// Flies samples [done, n) in rounds of `chunk` samples per rank: `work(begin, end)` returns the
/// records of [begin, end) in index order on every rank, rank 0 appends each gathered round to
/// `checkpoint` (null on the other ranks) and updates `progress`. SIGINT on rank 0 stops every
/// rank at the next round. Returns the samples done (< n when interrupted), or −1 when a rank
/// failed (it printed why; no rank is left waiting).
template <class Record, class Work>
long long RunRounds(const MpiWorld& world, long long n, long long done, long long chunk,
                    Checkpoint<Record>* checkpoint, Progress* progress, const std::string& command,
                    Work&& work) {
  StudyInterrupted().store(false);
  const auto previous = std::signal(SIGINT, OnStudyInterrupt);
  const long long round = static_cast<long long>(world.size()) * chunk;
  long long result = done;
  while (result < n) {
    if (world.BroadcastFromRoot(StudyInterrupted().load() ? 1 : 0) != 0) break;
    const long long last = std::min(n, result + round);
    const IndexRange part = ShardRange(last - result, world.rank(), world.size());
    std::vector<Record> local;
    bool ok = true;
    try {
      local = work(result + part.begin, result + part.end);
    } catch (const std::exception& e) {
      std::cerr << "ftquad " << command << " (rank " << world.rank() << "): " << e.what() << '\n';
      ok = false;
    }
    if (!world.AllOk(ok)) {
      result = -1;
      break;
    }
    const std::vector<Record> gathered = world.GatherToRoot(std::move(local), last - result);
    ok = true;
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
  std::signal(SIGINT, previous);
  if (progress) progress->Finish();
  return result;
}

}  // namespace ftq::cli
