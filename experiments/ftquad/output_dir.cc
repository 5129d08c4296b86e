#include "output_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>

namespace ftq {
namespace {

std::string Errno(int err) { return std::strerror(err); }

}  // namespace

OutputDir::OutputDir(std::filesystem::path dir, std::vector<std::string> command, Options options)
    : dir_(std::move(dir)), command_(std::move(command)) {
  std::error_code ec;
  if (std::filesystem::exists(dir_, ec) && !std::filesystem::is_directory(dir_, ec)) {
    throw OutputError(dir_, "exists and is not a directory");
  }
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw OutputError(dir_, "cannot create directory (" + ec.message() + ")");
  lock_fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock_fd_ < 0) throw OutputError(dir_, "cannot open directory (" + Errno(errno) + ")");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw OutputError(dir_, "in use by another ftquad process (its output directory is locked); "
                              "wait for it to finish or choose another --out");
    }
    throw OutputError(dir_, "cannot lock directory (" + Errno(err) + ")");
  }
  try {
    CheckReuse(options);
    WriteManifest(false);
  } catch (...) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw;
  }
}

OutputDir::~OutputDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // closing the descriptor releases the flock
}

void OutputDir::CheckReuse(const Options& options) {
  std::vector<std::string> present;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    present.push_back(entry.path().filename().string());
  }
  std::sort(present.begin(), present.end());
  if (present.empty() || options.resume) return;
  if (!options.force) {
    std::string list;
    for (size_t i = 0; i < present.size() && i < 4; ++i) list += (i ? ", " : "") + present[i];
    if (present.size() > 4) list += ", ...";
    throw OutputError(dir_, "holds another run's files (" + list + "); pass " + options.force_flag +
                                " to replace them, or choose another --out");
  }
  // --force: remove what the previous run wrote (its manifest's outputs, the manifest, and any
  // temp file a killed run left); anything else is not ours to delete and stays.
  std::set<std::string> doomed(options.outputs.begin(), options.outputs.end());
  doomed.insert(kManifest);
  std::ifstream in(dir_ / kManifest);
  if (in) {
    try {
      const nlohmann::json old = nlohmann::json::parse(in);
      for (const auto& o : old.value("outputs", nlohmann::json::array())) {
        doomed.insert(o.value("path", std::string()));
      }
    } catch (const std::exception&) {  // a torn manifest names nothing more
    }
  }
  for (const std::string& name : present) {
    const bool temp = name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0;
    const std::filesystem::path p = dir_ / name;
    if (!(temp || doomed.count(name)) || std::filesystem::is_directory(p)) continue;
    std::error_code ec;
    std::filesystem::remove(p, ec);
    if (ec) throw OutputError(p, "cannot remove the previous run's file (" + ec.message() + ")");
  }
}

void OutputDir::Write(const std::string& name, std::string_view text) {
  Record(WriteFileAtomically(dir_ / name, text));
}

void OutputDir::WriteJson(const std::string& name, const nlohmann::json& j) {
  Write(name, j.dump(2) + "\n");
}

void OutputDir::Record(FileRecord record) {
  const std::filesystem::path p(record.path);
  record.path = p.lexically_relative(dir_).string();
  if (record.path.empty() || record.path.rfind("..", 0) == 0) record.path = p.string();
  for (FileRecord& r : outputs_) {
    if (r.path == record.path) {
      r = std::move(record);
      return;
    }
  }
  outputs_.push_back(std::move(record));
}

void OutputDir::RecordExisting(const std::string& name) { Record(HashFile(dir_ / name, (dir_ / name).string())); }

void OutputDir::RecordInput(const std::string& path) {
  if (path.empty()) return;
  inputs_.push_back(HashFile(path, path));
}

void OutputDir::Finish() { WriteManifest(true); }

void OutputDir::WriteManifest(bool complete) {
  auto files = [](const std::vector<FileRecord>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const FileRecord& r : v) a.push_back({{"path", r.path}, {"bytes", r.bytes}, {"sha256", r.sha256}});
    return a;
  };
  nlohmann::json m = {{"format", 1},
                      {"complete", complete},
                      {"argv", command_},
                      {"inputs", files(inputs_)},
                      {"outputs", files(outputs_)}};
  for (const auto& [k, v] : notes_.items()) m[k] = v;
  WriteFileAtomically(dir_ / kManifest, m.dump(2) + "\n");
}

}  // namespace ftq
