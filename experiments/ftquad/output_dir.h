// The directory of one run of a command: created, locked against a second process (flock on the
// directory itself; released when the process ends, even by kill -9), refused when it holds another
// run's files unless `force` (or `resume`), and a manifest.json written first with "complete": false
// and last with every output's size and SHA-256 and "complete": true (docs/outputs.md). Its files
// are written with core's checked writers (ftq/output_files.h); every failure is an OutputError.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ftq/output_files.h"

namespace ftq {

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
