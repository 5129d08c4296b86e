// report.json of `ftquad tune` (fields documented in docs/tuning-reference.md), built from a
// TuneResult; the Python module's tune() returns the same object.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "ftq/params.h"
#include "ftq/tuning/tuner.h"
#include "ftq/tuning/tuning_spec.h"

namespace ftq::tuning {

/// The whole report of a run of `spec` on `base`. `scenario_file` (empty: the built-in scenario,
/// written as null) and `tuning_file` are recorded as given.
nlohmann::json TuneReportToJson(const Scenario& base, const TuningSpec& spec, const TuneResult& r,
                                const std::string& scenario_file, const std::string& tuning_file);

/// run.json: the timings of this run (report.json holds none, docs/outputs.md).
nlohmann::json TuneRunJson(const TuneResult& r);

/// The scenario with the best gains, named "<base>-tuned": what best.yaml holds.
Scenario TunedScenario(const Scenario& base, const TuneResult& r);

}  // namespace ftq::tuning
