// Output files a user can trust: every byte checked on its way to disk, a file appears under its
// name complete or not at all, and a run's directory says whether the run finished.
//
//   AtomicFile   one output written to "<name>.tmp", every write(2) checked, then flushed, fsync'ed,
//                closed (checked) and renamed over "<name>". Destroyed without Commit() (an
//                exception, a full disk) it removes the temp file: no ".tmp" is ever left behind
//                by a failure this process survives.
//   AppendFile   a journal or a checkpoint stream: records appended in place, every write checked,
//                Flush() pushes them to the kernel (a killed process loses at most the record in
//                flight).
//   FileRecord   what was written (size, SHA-256): the command's run directory
//                (experiments/ftquad/output_dir.h) lists every file in its manifest.
//
// Every failure is an OutputError whose what() is "PATH: reason" (the errno text); commands turn
// it into exit code 1. Core writes no files itself: the tuning journal, the Monte-Carlo engine's
// streamed records and every ftquad command go through these classes. A run's directory (its lock,
// --force, the manifest) belongs to the command line and lives there.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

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
  const std::filesystem::path& path() const { return path_; }

 protected:
  CheckedWriter(std::filesystem::path path, std::filesystem::path file, int flags);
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
  ~AppendFile();
  void Close();  ///< Flush, fsync and close, checked
};

/// Writes `text` to `path` atomically (AtomicFile, committed).
FileRecord WriteFileAtomically(const std::filesystem::path& path, std::string_view text);

}  // namespace ftq
