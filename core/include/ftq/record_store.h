// The per-sample records of a study, read in index order as often as a reduction needs: a vector in
// memory, or a file of raw records on disk (RecordFile: the ftquad commands' checkpoint, the Python
// module's anonymous temporary file), so that a reduction never holds every record — it keeps at
// most a few doubles per sample and the few records it reports.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string_view>
#include <type_traits>
#include <vector>

namespace ftq {

template <class Record>
class RecordStore {
 public:
  virtual ~RecordStore() = default;
  virtual long long size() const = 0;
  virtual Record At(long long index) const = 0;
  /// f(index, record) for every sample, in index order.
  virtual void ForEach(const std::function<void(long long, const Record&)>& f) const = 0;
};

/// A RecordStore over records held in memory (records[i] is sample i).
template <class Record>
class VectorRecords : public RecordStore<Record> {
 public:
  explicit VectorRecords(const std::vector<Record>& records) : records_(records) {}
  long long size() const override { return static_cast<long long>(records_.size()); }
  Record At(long long index) const override { return records_[static_cast<size_t>(index)]; }
  void ForEach(const std::function<void(long long, const Record&)>& f) const override {
    for (size_t i = 0; i < records_.size(); ++i) f(static_cast<long long>(i), records_[i]);
  }

 private:
  const std::vector<Record>& records_;
};

class AppendFile;

/// Fixed-size records as raw bytes in one file after a header line, appended in index order through
/// an AppendFile (every write checked; Flush() hands them to the kernel, so a killed process loses
/// at most what it appended since) and read back with pread(2) through a second descriptor. The
/// byte level of RecordFile, one implementation for every record type. Errors are OutputErrors.
class RecordBytesFile {
 public:
  enum class Open {
    kCreate,    ///< `path` created (or emptied), `header` and a newline written first
    kContinue,  ///< `path` as kCreate left it (the caller has checked its first line is `header`):
                ///< a torn last record (a kill mid-write) is cut off, appends follow the last whole one
    kTemporary  ///< a new file in the directory `path`, unlinked at once: it takes no name and
                ///< vanishes with the descriptors, even after kill -9 (`header` is ignored)
  };
  RecordBytesFile(const std::filesystem::path& path, std::string_view header, size_t record_bytes, Open open);
  /// $TMPDIR, or /tmp when it is unset or empty (not checked here: kTemporary names it when it fails).
  static std::filesystem::path TempDirectory();
  RecordBytesFile(const RecordBytesFile&) = delete;
  RecordBytesFile& operator=(const RecordBytesFile&) = delete;
  ~RecordBytesFile();

  long long size() const { return count_; }
  const std::filesystem::path& path() const { return path_; }
  /// Appends `count` records (buffered; readable after Flush or Close).
  void Append(const void* records, long long count);
  void Flush();
  /// Syncs and closes the writer; the records stay readable.
  void Close();
  /// Closes both descriptors and removes the file.
  void Remove();
  /// Records [first, first + count) into `out`.
  void Read(long long first, long long count, void* out) const;

 private:
  std::filesystem::path path_;
  size_t record_bytes_;
  std::uint64_t offset_ = 0;  ///< bytes of the header line
  long long count_ = 0;
  std::unique_ptr<AppendFile> writer_;
  int read_fd_ = -1;
};

/// A RecordStore of trivially copyable records kept in a RecordBytesFile: memory does not grow with
/// the number of records (ForEach reads blocks of kBlock records).
template <class Record>
class RecordFile : public RecordStore<Record>, private RecordBytesFile {
  static_assert(std::is_trivially_copyable_v<Record>, "records are stored as bytes");

 public:
  using RecordBytesFile::Open, RecordBytesFile::Flush, RecordBytesFile::Close, RecordBytesFile::Remove,
      RecordBytesFile::path;
  static constexpr long long kBlock = 4096;

  /// An anonymous file in the temp directory (TMPDIR, else /tmp), gone when this is destroyed.
  RecordFile() : RecordBytesFile(TempDirectory(), "", sizeof(Record), Open::kTemporary) {}
  RecordFile(const std::filesystem::path& path, std::string_view header, Open open)
      : RecordBytesFile(path, header, sizeof(Record), open) {}

  void Append(const Record& r) { RecordBytesFile::Append(&r, 1); }
  void Append(const std::vector<Record>& records) {
    RecordBytesFile::Append(records.data(), static_cast<long long>(records.size()));
  }

  long long size() const override { return RecordBytesFile::size(); }
  Record At(long long index) const override {
    Record r;
    Read(index, 1, &r);
    return r;
  }
  void ForEach(const std::function<void(long long, const Record&)>& f) const override {
    std::vector<Record> block;
    for (long long first = 0; first < size(); first += kBlock) {
      block.resize(static_cast<size_t>(std::min(kBlock, size() - first)));
      Read(first, static_cast<long long>(block.size()), block.data());
      for (size_t k = 0; k < block.size(); ++k) f(first + static_cast<long long>(k), block[k]);
    }
  }
};

}  // namespace ftq
