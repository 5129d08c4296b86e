// The output writer: SHA-256 against FIPS 180-4 vectors, temp-and-rename, a failed write reported
// with the path and leaving no temp file (the run directory's tests: tests/experiments).
#include "ftq/output_files.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../temp_dir.h"

namespace ftq {
namespace {

std::filesystem::path Fresh(const std::string& name) { return test::ScratchPath("output_files_" + name); }

std::string Hash(const std::string& s) {
  Sha256 h;
  h.Update(s);
  return h.HexDigest();
}

TEST(Sha256, MatchesTheStandardsVectors) {
  EXPECT_EQ(Hash(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Hash("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Hash("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  Sha256 split;  // fed in pieces that straddle the 64-byte blocks
  std::string million(1000000, 'a');
  for (size_t i = 0; i < million.size(); i += 777) split.Update(std::string_view(million).substr(i, 777));
  EXPECT_EQ(split.HexDigest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(AtomicFile, AppearsOnlyWhenCommitted) {
  const auto dir = Fresh("commit");
  std::filesystem::create_directories(dir);
  {
    AtomicFile f(dir / "a.csv");
    f.Line("x,y");
    EXPECT_TRUE(std::filesystem::exists(dir / "a.csv.tmp"));
    EXPECT_FALSE(std::filesystem::exists(dir / "a.csv"));
    const FileRecord r = f.Commit();
    EXPECT_EQ(r.bytes, 4u);
    EXPECT_EQ(r.sha256, Hash("x,y\n"));
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "a.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.csv.tmp"));
  {
    AtomicFile f(dir / "b.csv");  // abandoned (as by an exception): no temp file, no file
    f.Write("partial");
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "b.csv.tmp"));
  EXPECT_FALSE(std::filesystem::exists(dir / "b.csv"));
}

TEST(AppendFile, AFullDeviceIsAnErrorWithThePath) {
  // /dev/full refuses every write with ENOSPC, like a full disk.
  AppendFile f("/dev/full", /*truncate=*/false);
  f.Write(std::string(100, 'x'));  // buffered
  try {
    f.Flush();
    FAIL() << "a write to /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: write failed (No space left on device)");
  }
}

}  // namespace
}  // namespace ftq
