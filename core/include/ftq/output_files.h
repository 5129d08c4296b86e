// Output files a user can trust: every byte checked on its way to disk, a file appears under its
// name complete or not at all, and a run's directory says whether the run finished.
//
//   AtomicFile   one output written to "<name>.tmp", every write(2) checked, then flushed, fsync'ed,
//                closed (checked) and renamed over "<name>". Destroyed without Commit() (an
//                exception, a full disk) it removes the temp file: no ".tmp" is ever left behind
//                by a failure this process survives.
//   AppendFile   a journal or a checkpoint stream: records appended in place, every write checked,
//                Flush() pushes them to the kernel (a killed process loses at most the record in
//                flight), Sync() also to the disk.
//   OutputDir    the directory of one run: created, locked against a second process (flock on the
//                directory itself; released when the process ends, even by kill -9), refused when
//                it holds another run's files unless `force` (or `resume`), and a manifest.json
//                written first with "complete": false and last with every output's size and SHA-256
//                and "complete": true (docs/outputs.md).
//
// Every failure is an OutputError whose what() is "PATH: reason" (the errno text); commands turn
// it into exit code 1. Core writes no files itself: the tuning journal, the Monte-Carlo engine's
// streamed records and every ftquad command go through these classes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftq {

/// An output that could not be written (or a directory that may not be used).
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& path, const std::string& reason)
      : std::runtime_error(path.string() + ": " + reason), path_(path) {}
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Streaming SHA-256 (FIPS 180-4), for the manifest.
class Sha256 {
 public:
  Sha256();
  void Update(std::string_view bytes);
  /// 64 lowercase hex digits; the object is spent afterwards.
  std::string HexDigest();

 private:
  void Block(const unsigned char* p);
  std::uint32_t h_[8];
  unsigned char buf_[64];
  std::uint64_t length_ = 0;  ///< bytes hashed so far
  size_t fill_ = 0;
};

/// SHA-256 and size of a file on disk; throws OutputError when it cannot be read.
struct FileRecord {
  std::string path;        ///< as recorded: relative to the output directory, or as given
  std::uint64_t bytes = 0;
  std::string sha256;
};
FileRecord HashFile(const std::filesystem::path& file, std::string recorded_as);

/// Checked writes to a file descriptor through a 64 KiB buffer (shared by the two file kinds).
class CheckedWriter {
 public:
  CheckedWriter(const CheckedWriter&) = delete;
  CheckedWriter& operator=(const CheckedWriter&) = delete;
  /// Appends bytes; throws OutputError (with the final path) when the kernel refuses them.
  void Write(std::string_view bytes);
  void Line(std::string_view line) {
    Write(line);
    Write("\n");
  }
  /// Hands the buffered bytes to the kernel (write(2)), checked.
  void Flush();
  std::uint64_t bytes() const { return bytes_; }
  const std::filesystem::path& path() const { return path_; }

 protected:
  CheckedWriter(std::filesystem::path path, std::filesystem::path file, int flags);
  CheckedWriter(CheckedWriter&& other) noexcept;
  ~CheckedWriter();
  void SyncAndClose();  ///< Flush, fsync, close: each checked
  void CloseQuietly() noexcept;

  std::filesystem::path path_;  ///< the name the user sees (the final path)
  std::filesystem::path file_;  ///< the file written (the temp file for AtomicFile)
  int fd_ = -1;
  std::string buffer_;
  std::uint64_t bytes_ = 0;
  Sha256 hash_;
};

class AtomicFile : public CheckedWriter {
 public:
  /// Opens "<path>.tmp" for writing (truncating a stale one).
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(AtomicFile&&) noexcept = default;
  ~AtomicFile();  ///< not committed: closes and removes the temp file
  /// Flush, fsync, close and rename into place; returns the size and hash of what was written.
  FileRecord Commit();

 private:
  bool committed_ = false;
};

class AppendFile : public CheckedWriter {
 public:
  /// Opens `path` for appending (created when absent; `truncate` empties it first).
  AppendFile(std::filesystem::path path, bool truncate);
  AppendFile(AppendFile&&) noexcept = default;
  ~AppendFile();
  void Sync();   ///< Flush and fsync
  void Close();  ///< Sync and close, checked
};

/// Writes `text` to `path` atomically (AtomicFile, committed).
FileRecord WriteFileAtomically(const std::filesystem::path& path, std::string_view text);

class OutputDir {
 public:
  struct Options {
    bool force = false;   ///< reuse a directory holding another run's files (they are removed)
    bool resume = false;  ///< continue the run whose files are there (nothing removed)
    std::string force_flag = "--force";  ///< how the refusal message names the way out
    /// Names this command writes: `force` removes them even when no manifest lists them (a run
    /// killed before its manifest, or one older than manifests).
    std::vector<std::string> outputs;
  };
  /// Creates `dir`, takes its lock, checks it may be used and writes manifest.json with
  /// "complete": false. `command` is the command line recorded in the manifest.
  OutputDir(std::filesystem::path dir, std::vector<std::string> command, Options options);
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  ~OutputDir();  ///< releases the lock

  const std::filesystem::path& path() const { return dir_; }
  std::filesystem::path operator/(const std::string& name) const { return dir_ / name; }

  /// An output of this run; Commit() it, then Record() what it returns.
  AtomicFile Create(const std::string& name) const { return AtomicFile(dir_ / name); }
  /// Writes a whole output atomically and records it.
  void Write(const std::string& name, std::string_view text);
  void WriteJson(const std::string& name, const nlohmann::json& j);
  /// Records a committed output (its path is made relative to the directory).
  void Record(FileRecord record);
  /// Records a file written in place (an appended journal): hashed as it is now.
  void RecordExisting(const std::string& name);
  /// Records an input file (size and hash, path as given); an empty path records nothing.
  void RecordInput(const std::string& path);
  /// Extra top-level manifest fields (e.g. "resumed": true).
  void Note(const std::string& key, nlohmann::json value) { notes_[key] = std::move(value); }
  /// Writes manifest.json with "complete": true: the run's last write.
  void Finish();

  static constexpr const char* kManifest = "manifest.json";

 private:
  void CheckReuse(const Options& options);
  void WriteManifest(bool complete);

  std::filesystem::path dir_;
  std::vector<std::string> command_;
  int lock_fd_ = -1;
  std::vector<FileRecord> inputs_, outputs_;
  nlohmann::json notes_ = nlohmann::json::object();
};

}  // namespace ftq
