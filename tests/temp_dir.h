// One scratch directory per test process, so that concurrent test runs (two build trees, two
// ctest -j jobs, two users) never share a file. Every test that writes files takes its paths from
// here; none names a fixed path under /tmp.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace ftq::test {

/// This process's own directory, made by mkdtemp under the gtest temp dir (TEST_TMPDIR, TMPDIR or
/// /tmp) on first use and removed with its contents when the process exits (kept if the
/// environment sets FTQ_KEEP_TEST_DIRS, for a look after a failure).
inline const std::filesystem::path& ProcessTempDir() {
  struct Owned {
    std::filesystem::path path;
    Owned() {
      std::string pattern = (std::filesystem::path(::testing::TempDir()) / "ftq_test_XXXXXX").string();
      if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
      path = pattern;
    }
    ~Owned() {
      if (std::getenv("FTQ_KEEP_TEST_DIRS") != nullptr) return;
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Owned dir;
  return dir.path;
}

/// A path named `name` inside this process's directory, absent on return (nothing is created).
inline std::filesystem::path ScratchPath(const std::string& name) {
  const auto p = ProcessTempDir() / name;
  std::filesystem::remove_all(p);
  return p;
}

/// A fresh, empty directory named after the running test (plus `suffix`) in this process's one.
inline std::filesystem::path FreshTestDir(const std::string& suffix = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = ScratchPath(std::string(info->test_suite_name()) + "_" + info->name() + suffix);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace ftq::test
