#include "ftq/output_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace ftq {
namespace {

std::string Errno(int err) { return std::strerror(err); }

constexpr std::array<std::uint32_t, 64> kK = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

std::uint32_t Rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

/// write(2) until every byte is taken; EINTR retried, anything else is the caller's error.
int WriteAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  return 0;
}

}  // namespace

// ---- Sha256 ---------------------------------------------------------------------------------

Sha256::Sha256()
    : h_{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab,
         0x5be0cd19} {}

void Sha256::Block(const unsigned char* p) {
  std::uint32_t w[64];
  for (int i = 0; i < 16; ++i) {
    w[i] = (std::uint32_t(p[4 * i]) << 24) | (std::uint32_t(p[4 * i + 1]) << 16) |
           (std::uint32_t(p[4 * i + 2]) << 8) | std::uint32_t(p[4 * i + 3]);
  }
  for (int i = 16; i < 64; ++i) {
    const std::uint32_t s0 = Rotr(w[i - 15], 7) ^ Rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
    const std::uint32_t s1 = Rotr(w[i - 2], 17) ^ Rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
    w[i] = w[i - 16] + s0 + w[i - 7] + s1;
  }
  std::uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6], h = h_[7];
  for (int i = 0; i < 64; ++i) {
    const std::uint32_t t1 = h + (Rotr(e, 6) ^ Rotr(e, 11) ^ Rotr(e, 25)) + ((e & f) ^ (~e & g)) + kK[i] + w[i];
    const std::uint32_t t2 = (Rotr(a, 2) ^ Rotr(a, 13) ^ Rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
    h = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  h_[0] += a, h_[1] += b, h_[2] += c, h_[3] += d, h_[4] += e, h_[5] += f, h_[6] += g, h_[7] += h;
}

void Sha256::Update(std::string_view bytes) {
  length_ += bytes.size();
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  size_t n = bytes.size();
  while (n > 0) {
    const size_t take = std::min(n, sizeof buf_ - fill_);
    std::memcpy(buf_ + fill_, p, take);
    fill_ += take, p += take, n -= take;
    if (fill_ == sizeof buf_) {
      Block(buf_);
      fill_ = 0;
    }
  }
}

std::string Sha256::HexDigest() {
  const std::uint64_t bits = length_ * 8;
  Update("\x80");
  while (fill_ != 56) Update(std::string_view("", 1));  // the terminating NUL: one zero byte
  unsigned char len[8];
  for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
  Update(std::string_view(reinterpret_cast<const char*>(len), 8));
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (std::uint32_t v : h_) {
    for (int s = 28; s >= 0; s -= 4) out += kHex[(v >> s) & 0xf];
  }
  return out;
}

FileRecord HashFile(const std::filesystem::path& file, std::string recorded_as) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw OutputError(file, "cannot read (" + Errno(errno) + ")");
  Sha256 h;
  FileRecord r;
  r.path = std::move(recorded_as);
  std::string chunk(1 << 16, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<size_t>(in.gcount());
    h.Update(std::string_view(chunk.data(), got));
    r.bytes += got;
  }
  if (in.bad()) throw OutputError(file, "read error");
  r.sha256 = h.HexDigest();
  return r;
}

// ---- CheckedWriter --------------------------------------------------------------------------

CheckedWriter::CheckedWriter(std::filesystem::path path, std::filesystem::path file, int flags)
    : path_(std::move(path)), file_(std::move(file)) {
  fd_ = ::open(file_.c_str(), flags | O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(path_, "cannot create (" + Errno(errno) + ")");
  buffer_.reserve(1 << 16);
}

CheckedWriter::~CheckedWriter() { CloseQuietly(); }

void CheckedWriter::CloseQuietly() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void CheckedWriter::Write(std::string_view bytes) {
  if (fd_ < 0) throw OutputError(path_, "write after close");
  hash_.Update(bytes);
  bytes_ += bytes.size();
  if (buffer_.size() + bytes.size() > (1 << 16)) Flush();
  if (bytes.size() >= (1 << 16)) {
    if (const int err = WriteAll(fd_, bytes.data(), bytes.size())) {
      throw OutputError(path_, "write failed (" + Errno(err) + ")");
    }
    return;
  }
  buffer_.append(bytes);
}

void CheckedWriter::Flush() {
  if (fd_ < 0 || buffer_.empty()) return;
  const int err = WriteAll(fd_, buffer_.data(), buffer_.size());
  buffer_.clear();
  if (err) throw OutputError(path_, "write failed (" + Errno(err) + ")");
}

void CheckedWriter::SyncAndClose() {
  Flush();
  // fsync: the rename that follows must not install a name whose data is still only in memory
  // (after a crash, ext4 and xfs could otherwise show a complete name with empty contents).
  if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    CloseQuietly();
    throw OutputError(path_, "fsync failed (" + Errno(err) + ")");
  }
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0 && errno != EINTR) throw OutputError(path_, "close failed (" + Errno(errno) + ")");
}

// ---- AtomicFile, AppendFile -----------------------------------------------------------------

AtomicFile::AtomicFile(std::filesystem::path path)
    : CheckedWriter(path, path.string() + ".tmp", O_TRUNC) {}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  CloseQuietly();
  ::unlink(file_.c_str());
}

FileRecord AtomicFile::Commit() {
  committed_ = true;  // from here on the temp file is renamed into place or removed
  try {
    SyncAndClose();
  } catch (...) {
    ::unlink(file_.c_str());
    throw;
  }
  if (::rename(file_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(file_.c_str());
    throw OutputError(path_, "cannot rename the finished temp file into place (" + Errno(err) + ")");
  }
  return {path_.string(), bytes_, hash_.HexDigest()};
}

AppendFile::AppendFile(std::filesystem::path path, bool truncate)
    : CheckedWriter(path, path, O_APPEND | (truncate ? O_TRUNC : 0)) {}

AppendFile::~AppendFile() {
  try {
    Flush();
  } catch (...) {  // a destructor cannot report; Close() is the checked way to end
  }
}

void AppendFile::Close() {
  if (fd_ >= 0) SyncAndClose();
}

FileRecord WriteFileAtomically(const std::filesystem::path& path, std::string_view text) {
  AtomicFile f(path);
  f.Write(text);
  return f.Commit();
}

}  // namespace ftq
