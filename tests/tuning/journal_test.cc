// The journal: round-trip number text, append + reopen, a row cut short by a kill, refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "ftq/random.h"
#include "ftq/tuning/journal.h"
#include "test_util.h"

namespace ftq::tuning {
namespace {

JournalEntry Entry(std::vector<double> values, double cost, CandidateStatus status = CandidateStatus::kOk) {
  JournalEntry e;
  e.stage = "GN_DIRECT_L";
  e.elapsed_s = 0.125 * values.size();
  e.values = std::move(values);
  e.result.cost = cost;
  e.result.status = status;
  e.result.t_max_s = 4388.776;
  for (int k = 0; k < kMetricCount; ++k) e.result.mean_metrics[k] = 0.1 * k + cost;
  return e;
}

TEST(Journal, RoundTripTextReadsBackToTheSameDouble) {
  Rng rng(3, 0);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(rng.Uniform(-1.0, 1.0), static_cast<int>(rng.Uniform(-60, 60)));
    EXPECT_EQ(std::stod(RoundTrip(x)), x) << RoundTrip(x);
  }
  EXPECT_EQ(RoundTrip(21.0), "21");
  EXPECT_EQ(RoundTrip(0.1), "0.1");
  EXPECT_EQ(RoundTrip(-0.0), "0");
}

TEST(Journal, AppendsFlushesAndAnswersAResume) {
  const auto dir = testing::FreshDir();
  const std::vector<std::string> names{"rho11", "lambda12[2]"};
  {
    Journal j(dir, names, /*resume=*/false);
    j.Append(Entry({21.0, 0.1}, 7.5));
    j.Append(Entry({1.0 / 3.0, 2e-7}, 3.25, CandidateStatus::kDiverged));
    // Flushed per row: readable while the writer is still open.
    std::ifstream in(dir / "history.csv");
    std::string header, line;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("evaluation,stage,elapsed_s,cost,status,diverged,first_divergence_s,t_max_s,"
                           "rho11,lambda12[2],mean_rms_position_error,",
                           0),
              0u)
        << header;
    int rows = 0;
    while (std::getline(in, line)) ++rows;
    EXPECT_EQ(rows, 2);
  }
  Journal j(dir, names, /*resume=*/true);
  ASSERT_EQ(j.entries().size(), 2u);
  const JournalEntry* e = j.Find(Journal::Key({1.0 / 3.0, 2e-7}));
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->evaluation, 2);
  EXPECT_EQ(e->result.cost, 3.25);
  EXPECT_EQ(e->result.status, CandidateStatus::kDiverged);
  EXPECT_EQ(e->values[0], 1.0 / 3.0);
  EXPECT_EQ(e->result.mean_metrics[3], 0.1 * 3 + 3.25);
  EXPECT_EQ(e->result.t_max_s, 4388.776);
  EXPECT_EQ(j.Find(Journal::Key({1.0 / 3.0, 2.0000000000000004e-7})), nullptr);  // exact match only
  EXPECT_EQ(j.elapsed_offset(), 0.25);
  EXPECT_EQ(j.Append(Entry({5, 5}, 1)).evaluation, 3);
}

// A mean with no value (a settling time some instance did not reach) is an empty cell and reads
// back as missing, never as a number.
TEST(Journal, AMissingMeanIsAnEmptyCell) {
  const auto dir = testing::FreshDir();
  const int k = MetricIndex("settling_time_position");
  {
    Journal j(dir, {"rho11"}, /*resume=*/false);
    JournalEntry e = Entry({21.0}, 7.5);
    e.result.mean_missing[k] = true;
    j.Append(e);
  }
  std::ifstream in(dir / "history.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  // column of mean_settling_time_position: count the commas before it in the header
  const size_t at = header.find("mean_settling_time_position");
  ASSERT_NE(at, std::string::npos);
  const auto column = std::count(header.begin(), header.begin() + at, ',');
  size_t pos = 0;
  for (long i = 0; i < column; ++i) pos = row.find(',', pos) + 1;
  EXPECT_EQ(row[pos], ',') << row;  // empty cell
  Journal again(dir, {"rho11"}, /*resume=*/true);
  ASSERT_EQ(again.entries().size(), 1u);
  EXPECT_TRUE(again.entries()[0].result.mean_missing[k]);
  EXPECT_FALSE(again.entries()[0].result.Mean(k).has_value());
  EXPECT_EQ(again.entries()[0].result.Mean(3), 0.1 * 3 + 7.5);
}

TEST(Journal, DropsARowCutShortByAKill) {
  const auto dir = testing::FreshDir();
  const std::vector<std::string> names{"mu"};
  {
    Journal j(dir, names, false);
    j.Append(Entry({1.01}, 2.0));
    j.Append(Entry({1.02}, 1.0));
  }
  {
    std::ofstream out(dir / "history.csv", std::ios::app);
    out << "3,GN_DIRECT_L,0.3,0.5,ok,0,0,44";  // no newline: the row in flight
  }
  Journal j(dir, names, true);
  EXPECT_EQ(j.entries().size(), 2u);
  EXPECT_EQ(j.Find(Journal::Key({1.03})), nullptr);
  j.Append(Entry({1.03}, 0.5));
  Journal again(dir, names, true);
  EXPECT_EQ(again.entries().size(), 3u);  // the partial row is gone, the new one complete
}

TEST(Journal, RefusesToOverwriteOrToResumeAnotherParameterList) {
  const auto dir = testing::FreshDir();
  { Journal j(dir, {"rho11"}, false); }
  EXPECT_THROW(Journal(dir, {"rho11"}, false), std::runtime_error);
  try {
    Journal j(dir, {"rho12"}, true);
    FAIL() << "resumed with other columns";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("history.csv:1: columns differ"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(dir / "history.csv", std::ios::app);
    out << "1,GN_DIRECT_L,0.1,abc,ok,0,0,1,21" << std::string(kMetricCount, ',') << "\n";
  }
  try {
    Journal j(dir, {"rho11"}, true);
    FAIL() << "accepted a malformed row";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("history.csv:2"), std::string::npos) << e.what();
  }
}

TEST(Journal, StoresResidualVectorsAndDropsATruncatedOne) {
  const auto dir = testing::FreshDir();
  const std::vector<double> r{1.5, -2.25, 1e-300, 3.0};
  {
    Journal j(dir, {"a"}, false);
    j.AppendResiduals("1", r);
    j.AppendResiduals("2", {9.0, 9.0});
  }
  // Cut the last record in the middle of its numbers.
  const auto size = std::filesystem::file_size(dir / "residuals.bin");
  std::filesystem::resize_file(dir / "residuals.bin", size - 5);
  Journal j(dir, {"a"}, true);
  ASSERT_NE(j.FindResiduals("1"), nullptr);
  EXPECT_EQ(*j.FindResiduals("1"), r);
  EXPECT_EQ(j.FindResiduals("2"), nullptr);
}

}  // namespace
}  // namespace ftq::tuning
