// Small scenarios and tuning files for the tuning tests: short horizons, few instances.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ftq/scenario_io.h"
#include "ftq/tuning/tuning_spec.h"
#include "../temp_dir.h"

namespace ftq::tuning::testing {

/// A 2 s set-point flight to (0.5, 0, 0.5) m from rest at the origin: 2000 RK4 steps per instance.
inline Scenario ShortScenario(double t_end = 2.0) {
  return ParseScenario("trajectory: {type: setpoint, position: [0.5, 0, 0.5]}\nsimulation: {t_end: " +
                           std::to_string(t_end) + "}\n",
                       "short-scenario");
}

/// A fresh directory named after the running test, in this test process's own temp dir.
inline std::filesystem::path FreshDir(const std::string& suffix = "") { return ftq::test::FreshTestDir(suffix); }

inline TuningSpec Parse(const std::string& text) { return ParseTuning(text, "test.tuning.yaml"); }

}  // namespace ftq::tuning::testing
