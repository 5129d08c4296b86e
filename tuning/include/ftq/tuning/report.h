// report.json of `ftquad tune` (fields documented in docs/tuning-reference.md), built from a
// TuneResult; the Python module's tune() returns the same object. Its `best_instances` hold one
// result record (ftq/result_record.h) per instance of the scenario set flown with the best gains,
// each replayed alone by
//   ftquad tune --scenario DIR/best.yaml --tuning FILE [--tuning-set ...] --replay k --out REPLAY
// which flies instance k of the set (the same trajectory, initial state and plant draw) with the
// gains of best.yaml and writes its summary.json and trajectory.csv.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "ftq/params.h"
#include "ftq/simulate.h"
#include "ftq/tuning/scenario_set.h"
#include "ftq/tuning/tuner.h"
#include "ftq/tuning/tuning_spec.h"

namespace ftq::tuning {

/// The whole report of a run of `spec` on `base`. `scenario_file` (empty: the built-in scenario,
/// written as null) is recorded as given; `best_yaml` is where best.yaml is written (the replays
/// of best_instances fly its gains). The command and the Python module both write it.
nlohmann::json TuneReportWithInstances(const Scenario& base, const TuningSpec& spec, const TuneResult& r,
                                       const std::string& scenario_file, const std::string& best_yaml,
                                       const std::vector<std::string>& tuning_overrides, int threads = 0);

/// run.json: the timings of this run (report.json holds none, docs/outputs.md).
nlohmann::json TuneRunJson(const TuneResult& r);

/// The scenario with the best gains, named "<base>-tuned": what best.yaml holds.
Scenario TunedScenario(const Scenario& base, const TuneResult& r);

/// best.yaml: the tuned scenario (TunedScenario) behind a comment line with its cost.
std::string BestYaml(const Scenario& base, const TuneResult& r, const std::string& tuning_file);

/// Flies every instance of `set` with `gains` in one batched call; `record` lists the instances
/// whose trajectories are recorded.
BatchResult FlyScenarioSet(const ScenarioSet& set, const CandidateGains& gains,
                           const std::vector<int>& record = {}, int threads = 0);

/// "ftquad tune --scenario FILE --tuning FILE [--tuning-set a=b ...]": the replay command of an
/// instance without its " --replay k --out DIR".
std::string TuneReplayPrefix(const std::string& scenario_file, const std::string& tuning_file,
                             const std::vector<std::string>& tuning_overrides);

/// One instance's record: {"instance": k, "label": "trajectory 0, initial 1, plant 0"} and the
/// result record, replayed by `replay_prefix --replay k --out DIR` (seed: the scenario set's).
nlohmann::json InstanceRecordJson(const ScenarioSet& set, int k, const InstanceResult& r,
                                  const std::string& replay_prefix, std::uint64_t seed);

}  // namespace ftq::tuning
