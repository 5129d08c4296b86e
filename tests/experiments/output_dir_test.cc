// A command's run directory (experiments/ftquad/output_dir.h): the lock against a second process and
// the reuse rule (another run's files refused unless --force, which removes only that run's).
#include "output_dir.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../temp_dir.h"

namespace ftq {
namespace {

std::filesystem::path Fresh(const std::string& name) { return test::ScratchPath("output_dir_" + name); }

TEST(OutputDir, RefusesAnotherRunsFilesAndASecondUser) {
  const auto dir = Fresh("dir");
  {
    OutputDir out(dir, {"ftquad", "test"}, {});
    out.Write("report.json", "{}\n");
    try {
      OutputDir second(dir, {"ftquad", "test"}, {});
      FAIL() << "a second OutputDir on a locked directory";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another ftquad process"), std::string::npos);
    }
    out.Finish();
  }
  try {
    OutputDir again(dir, {"ftquad", "test"}, {});
    FAIL() << "reused a directory holding another run's files";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds another run's files (manifest.json, report.json)"),
              std::string::npos)
        << e.what();
  }
  OutputDir::Options force;
  force.force = true;
  OutputDir replaced(dir, {"ftquad", "test"}, force);
  EXPECT_FALSE(std::filesystem::exists(dir / "report.json"));  // the earlier run's output is gone
  std::ifstream in(dir / OutputDir::kManifest);
  const auto m = nlohmann::json::parse(in);
  EXPECT_EQ(m["complete"], false);  // until Finish()
}

}  // namespace
}  // namespace ftq
