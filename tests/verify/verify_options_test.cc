// The verify options file: defaults, every section read, errors with file:line, --option overrides.
#include <gtest/gtest.h>

#include "ftq/verify/verify_options.h"
#include "ftq/yaml_fields.h"

namespace ftq::verify {
namespace {

TEST(VerifyOptions, DefaultsAreValid) {
  const VerifyOptions o = ParseVerifyOptions("", "empty.yaml");
  EXPECT_EQ(o.samples, 1000);
  EXPECT_EQ(o.sampling.mode, SampleMode::kUniform);
  EXPECT_EQ(o.settling.position, 0.05);
  EXPECT_NO_THROW(o.Validate());
}

TEST(VerifyOptions, ReadsEverySection) {
  const std::string text =
      "samples: 64\nseed: 9\neta: 0.25\nchunk: 16\nthreads: 2\n"
      "sampling: {mode: sobol, position: [1, 2, 3], velocity: 0, attitude: 0.1, body_rates: 0,\n"
      "           shells: 4, shell_min: 0.1, shell_max: 10}\n"
      "settling: {position: 0.1, attitude: 0.05}\n"
      "statistics: {confidence: 0.99, epsilon: 0.05, diverged_is_violation: false}\n"
      "falsification: {starts: 2, evaluations: 30, algorithm: LN_NELDERMEAD, initial_step: 0.5, xtol: 0.01}\n"
      "lyapunov: {runs: 3, fit_radius: 2.5, fit_stride: 2, ridge: 0}\n";
  const VerifyOptions o = ParseVerifyOptions(text, "v.yaml");
  EXPECT_EQ(o.samples, 64);
  EXPECT_EQ(o.seed, 9);
  EXPECT_EQ(o.eta, 0.25);
  EXPECT_EQ(o.chunk, 16);
  EXPECT_EQ(o.threads, 2);
  EXPECT_EQ(o.sampling.mode, SampleMode::kSobol);
  EXPECT_EQ(o.sampling.position, (Vec3{1, 2, 3}));
  EXPECT_EQ(o.sampling.velocity, (Vec3{0, 0, 0}));
  EXPECT_EQ(o.sampling.shells, 4);
  EXPECT_EQ(o.sampling.shell_max, 10.0);
  EXPECT_EQ(o.settling.attitude, 0.05);
  EXPECT_EQ(o.statistics.confidence, 0.99);
  EXPECT_FALSE(o.statistics.diverged_is_violation);
  EXPECT_EQ(o.falsification.algorithm, "LN_NELDERMEAD");
  EXPECT_EQ(o.falsification.evaluations, 30);
  EXPECT_EQ(o.lyapunov.runs, 3);
  EXPECT_EQ(o.lyapunov.ridge, 0.0);
  // The JSON echo carries the same values.
  const nlohmann::json j = VerifyOptionsToJson(o);
  EXPECT_EQ(j["sampling"]["mode"], "sobol");
  EXPECT_EQ(j["falsification"]["starts"], 2);
}

TEST(VerifyOptions, ErrorsPointAtTheLine) {
  try {
    ParseVerifyOptions("samples: 10\nsettling:\n  position: -1\n", "v.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "v.yaml:3");
    EXPECT_NE(std::string(e.what()).find("settling.position > 0"), std::string::npos) << e.what();
  }
  try {
    ParseVerifyOptions("sampling:\n  mode: halton\n", "v.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "v.yaml:2");
    EXPECT_NE(std::string(e.what()).find("uniform, sobol"), std::string::npos) << e.what();
  }
  try {
    ParseVerifyOptions("settlng: {position: 1}\n", "v.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'settlng'"), std::string::npos) << e.what();
  }
  try {
    ParseVerifyOptions("samples: 1.5\n", "v.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("whole number"), std::string::npos) << e.what();
  }
  try {
    ParseVerifyOptions("falsification: {algorithm: LD_LBFGS}\n", "v.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("derivative-free"), std::string::npos) << e.what();
  }
}

TEST(VerifyOptions, OverridesWinAndAreNamedAsOptions) {
  const VerifyOptions o = ParseVerifyOptions("samples: 10\n", "v.yaml", {"samples=20", "sampling.shells=3"});
  EXPECT_EQ(o.samples, 20);
  EXPECT_EQ(o.sampling.shells, 3);
  try {
    ParseVerifyOptions("", "v.yaml", {"statistics.confidence=2"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "--option statistics.confidence");
    EXPECT_NE(std::string(e.what()).find("0 < confidence < 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ftq::verify
