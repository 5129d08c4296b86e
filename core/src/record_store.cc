#include "ftq/record_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ftq/output_files.h"

namespace ftq {

RecordBytesFile::RecordBytesFile(const std::filesystem::path& path, std::string_view header,
                                 size_t record_bytes, Open open)
    : path_(path), record_bytes_(record_bytes) {
  if (open == Open::kTemporary) {
    std::string name = (path / "ftquad-records-XXXXXX").string();
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw OutputError(path, std::string("cannot create a temporary file (") + std::strerror(errno) + ")");
    ::close(fd);
    path_ = name;
  } else {
    offset_ = header.size() + 1;
  }
  if (open == Open::kContinue) {  // whole records after the header line
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path_, ec);
    if (ec) throw OutputError(path_, "cannot read (" + ec.message() + ")");
    count_ = size > offset_ ? static_cast<long long>((size - offset_) / record_bytes_) : 0;
    std::filesystem::resize_file(path_, offset_ + static_cast<std::uint64_t>(count_) * record_bytes_, ec);
    if (ec) throw OutputError(path_, "cannot cut a torn record off (" + ec.message() + ")");
  }
  writer_ = std::make_unique<AppendFile>(path_, /*truncate=*/open != Open::kContinue);
  if (open == Open::kCreate) writer_->Line(header);
  writer_->Flush();
  read_fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (read_fd_ < 0) throw OutputError(path_, std::string("cannot open for reading (") + std::strerror(errno) + ")");
  if (open == Open::kTemporary) ::unlink(path_.c_str());  // both descriptors keep the data
}

std::filesystem::path RecordBytesFile::TempDirectory() {
  const char* dir = std::getenv("TMPDIR");
  return dir != nullptr && *dir != '\0' ? dir : "/tmp";
}

RecordBytesFile::~RecordBytesFile() {
  if (read_fd_ >= 0) ::close(read_fd_);
}

void RecordBytesFile::Append(const void* records, long long count) {
  if (!writer_) throw OutputError(path_, "append after close");
  writer_->Write({static_cast<const char*>(records), static_cast<size_t>(count) * record_bytes_});
  count_ += count;
}

void RecordBytesFile::Flush() {
  if (writer_) writer_->Flush();
}

void RecordBytesFile::Close() {
  if (writer_) writer_->Close();
  writer_.reset();
}

void RecordBytesFile::Remove() {
  Close();
  if (read_fd_ >= 0) ::close(read_fd_);
  read_fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

void RecordBytesFile::Read(long long first, long long count, void* out) const {
  auto* p = static_cast<char*>(out);
  size_t left = static_cast<size_t>(count) * record_bytes_;
  auto at = static_cast<off_t>(offset_ + static_cast<std::uint64_t>(first) * record_bytes_);
  while (left > 0) {
    const ssize_t r = ::pread(read_fd_, p, left, at);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      throw OutputError(path_, "cannot read records " + std::to_string(first) + ".." +
                                   std::to_string(first + count) + " back" +
                                   (r < 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string()));
    }
    p += r;
    left -= static_cast<size_t>(r);
    at += r;
  }
}

}  // namespace ftq
