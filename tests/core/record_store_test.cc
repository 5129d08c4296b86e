// RecordFile: records read back as appended, in blocks and one by one; a continued file cuts a torn
// last record off; a temporary one takes no name in its directory.
#include "ftq/record_store.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../temp_dir.h"
#include "ftq/output_files.h"

namespace ftq {
namespace {

struct Row {
  long long index;
  double value[3];
};

Row MakeRow(long long i) { return {i, {0.5 * static_cast<double>(i), -1.0, 1e300}}; }

std::vector<long long> Indices(const RecordStore<Row>& store) {
  std::vector<long long> seen;
  store.ForEach([&](long long i, const Row& r) {
    EXPECT_EQ(r.index, i);
    EXPECT_EQ(r.value[0], 0.5 * static_cast<double>(i));
    seen.push_back(i);
  });
  return seen;
}

TEST(RecordFile, ReadsBackWhatWasAppendedAcrossBlocks) {
  const auto dir = test::FreshTestDir();
  const long long n = 2 * RecordFile<Row>::kBlock + 17;  // a partial last block
  RecordFile<Row> f(dir / "r.bin", "header line", RecordFile<Row>::Open::kCreate);
  std::vector<Row> first;
  for (long long i = 0; i < 100; ++i) first.push_back(MakeRow(i));
  f.Append(first);
  for (long long i = 100; i < n; ++i) f.Append(MakeRow(i));
  f.Close();
  EXPECT_EQ(f.size(), n);
  EXPECT_EQ(f.At(n - 1).index, n - 1);
  EXPECT_EQ(f.At(5).value[2], 1e300);
  const std::vector<long long> seen = Indices(f);
  ASSERT_EQ(static_cast<long long>(seen.size()), n);
  std::ifstream in(dir / "r.bin");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "header line");
  EXPECT_EQ(std::filesystem::file_size(dir / "r.bin"), line.size() + 1 + n * sizeof(Row));
  f.Remove();
  EXPECT_FALSE(std::filesystem::exists(dir / "r.bin"));
}

TEST(RecordFile, ContinueCutsATornRecordAndAppendsAfterTheLastWholeOne) {
  const auto dir = test::FreshTestDir();
  {
    RecordFile<Row> f(dir / "c.bin", "h", RecordFile<Row>::Open::kCreate);
    for (long long i = 0; i < 5; ++i) f.Append(MakeRow(i));
    f.Close();
  }
  {  // a kill -9 in the middle of record 5
    std::ofstream out(dir / "c.bin", std::ios::binary | std::ios::app);
    const Row torn = MakeRow(5);
    out.write(reinterpret_cast<const char*>(&torn), sizeof(Row) / 2);
  }
  RecordFile<Row> f(dir / "c.bin", "h", RecordFile<Row>::Open::kContinue);
  EXPECT_EQ(f.size(), 5);
  for (long long i = 5; i < 9; ++i) f.Append(MakeRow(i));
  f.Flush();
  EXPECT_EQ(Indices(f), (std::vector<long long>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(RecordFile, TemporaryLeavesNothingInItsDirectory) {
  const auto dir = test::FreshTestDir();
  RecordFile<Row> f(dir, "", RecordFile<Row>::Open::kTemporary);
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // unlinked at once: no name, even after kill -9
  for (long long i = 0; i < 10; ++i) f.Append(MakeRow(i));
  f.Close();
  EXPECT_EQ(Indices(f).size(), 10u);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(RecordFile, ATemporaryDirectoryThatIsNotThereIsAnOutputErrorNamingIt) {
  const auto dir = test::FreshTestDir() / "missing";
  try {
    RecordFile<Row> f(dir, "", RecordFile<Row>::Open::kTemporary);
    FAIL() << "created a file in a missing directory";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ftq
