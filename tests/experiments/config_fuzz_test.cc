// Seeded mutation fuzzing of the configuration readers (scenario, tuning, study, verify options):
// every shipped file is mutated a fixed number of times (byte flips to YAML punctuation and bad
// bytes, deleted and duplicated spans and lines, a second document, numbers replaced by extreme
// values) and read. A reader must either accept the text or throw std::invalid_argument (the one
// type of bad input: ConfigError, FieldError): any other exception, a hang or a crash fails.
// Deterministic (SplitMix64 from a fixed seed), a fixed budget of kMutationsPerFile per file.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "ftq/scenario_io.h"
#include "ftq/tuning/tuning_spec.h"
#include "ftq/verify/study.h"
#include "ftq/verify/verify_options.h"
#include "ftq/yaml_fields.h"

namespace ftq {
namespace {

constexpr int kMutationsPerFile = 1000;  // ~0.3 s per file on one core

std::uint64_t SplitMix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Mutate(std::string text, std::uint64_t& rng) {
  static const std::vector<std::string> kTokens = {
      ":", "-", "[", "]", "{", "}", ",", "\n", " ", "#", "&a", "*a", "!!str", "|", ">", "\"", "'",
      "---\n", "...\n", "\xff", std::string(1, '\0'), "\t", "1e308", "-1", ".nan", ".inf", "1e-300",
      "99999999999999999999", "0", "-0", "true", "null", "~", "[1, 2]", "{a: 1}", "\xc3\xa9"};
  const int edits = 1 + static_cast<int>(SplitMix(rng) % 3);
  for (int e = 0; e < edits; ++e) {
    const size_t n = text.size();
    const size_t at = n ? SplitMix(rng) % n : 0;
    const size_t len = 1 + SplitMix(rng) % 12;
    switch (SplitMix(rng) % 5) {
      case 0:  // replace a byte by a token
        text.replace(at, n ? 1 : 0, kTokens[SplitMix(rng) % kTokens.size()]);
        break;
      case 1:  // insert a token
        text.insert(at, kTokens[SplitMix(rng) % kTokens.size()]);
        break;
      case 2:  // delete a span
        text.erase(at, len);
        break;
      case 3: {  // duplicate a line (a repeated key, a repeated list item)
        const size_t start = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
        const size_t end = text.find('\n', at);
        text.insert(start, text.substr(start, (end == std::string::npos ? n : end + 1) - start));
        break;
      }
      default: {  // a number replaced by an extreme value
        const size_t d = text.find_first_of("0123456789", at);
        if (d != std::string::npos) {
          const size_t e2 = text.find_first_not_of("0123456789.e-", d);
          text.replace(d, (e2 == std::string::npos ? text.size() : e2) - d,
                       kTokens[22 + SplitMix(rng) % 8]);
        }
      }
    }
  }
  return text;
}

/// Reads every mutant of `file` with `read`; fails on any exception that is not bad input.
void Fuzz(const std::string& file, const std::function<void(const std::string&)>& read) {
  const std::string seed_text = Slurp(file);
  ASSERT_FALSE(seed_text.empty()) << file;
  std::uint64_t rng = 20261215;
  for (char c : file) rng = rng * 131 + static_cast<unsigned char>(c);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < kMutationsPerFile; ++i) {
    const std::string text = Mutate(seed_text, rng);
    if (std::getenv("FTQ_FUZZ_DUMP")) std::ofstream(std::getenv("FTQ_FUZZ_DUMP")) << text;
    try {
      read(text);
      ++accepted;
    } catch (const std::invalid_argument&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << file << " mutant " << i << ": " << typeid(e).name() << ": " << e.what()
                    << "\n--- text ---\n" << text;
      return;
    }
  }
  EXPECT_GT(rejected, 0) << file << ": no mutant was rejected; the mutations are too weak";
  ::testing::Test::RecordProperty(file + ".accepted", accepted);
}

const std::string kRoot = FTQ_SOURCE_DIR;

TEST(ConfigFuzz, ScenarioReader) {
  for (const char* f : {"paper.yaml", "paper-literal.yaml", "hover.yaml", "helix.yaml", "figure-eight.yaml"}) {
    Fuzz(kRoot + "/experiments/scenarios/" + f, [](const std::string& t) { ParseScenario(t, "mutant.yaml"); });
  }
}

TEST(ConfigFuzz, TuningReader) {
  Fuzz(kRoot + "/experiments/tuning/paper.tuning.yaml",
       [](const std::string& t) { tuning::ParseTuning(t, "mutant.yaml"); });
}

TEST(ConfigFuzz, StudyReader) {
  const Scenario nominal = DefaultScenario();
  for (const std::string f : {"/experiments/robustness/paper_uncertainty.yaml",
                              "/experiments/robustness/paper_saturation.yaml", "/tests/verify/data/mpi_study.yaml"}) {
    Fuzz(kRoot + f, [&](const std::string& t) { robustness::ParseStudy(t, "mutant.yaml", nominal); });
  }
}

TEST(ConfigFuzz, VerifyOptionsReader) {
  for (const char* f : {"box.yaml", "shells.yaml"}) {
    Fuzz(kRoot + "/experiments/verify/" + f,
         [](const std::string& t) { verify::ParseVerifyOptions(t, "mutant.yaml"); });
  }
}

}  // namespace
}  // namespace ftq
