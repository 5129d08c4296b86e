// The parts of `ftquad verify` that are not command-line plumbing, shared by the command and the
// Python module: the default scenario, the flags as option overrides, everything after the Monte
// Carlo (statistics, falsification, Lyapunov check, report.json, worst case), samples.csv rows.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftq/format.h"
#include "ftq/params.h"
#include "ftq/yaml_fields.h"
#include "ftq/verify/falsify.h"
#include "ftq/verify/lyapunov.h"
#include "ftq/verify/settling_study.h"
#include "ftq/verify/report.h"

namespace ftq::verify {

/// The scenario file at `path` with `overrides`, or (empty path) what `ftquad verify` checks
/// without --scenario: regulation to the origin for 20 s, "(built-in regulation scenario)".
/// Throws ConfigError.
Scenario LoadVerifyScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The flags of `ftquad verify` that set a verify option; each given one is an option override.
struct VerifyFlags {
  std::optional<long long> samples, seed;
  std::optional<int> shells, falsify, lyapunov_runs, threads;
  std::optional<std::string> mode, bound;
  std::optional<double> position_tol, attitude_tol, confidence;
};
/// The problem `ftquad verify` and the Python module's verify() solve: the (resolved) scenario with
/// the options of `config_file` ("" = the defaults), their --option overrides and the flags (each
/// given flag an option override that a message names by the flag); the study size checked; the
/// replay commands of the report set (VerifyProblem::replay_prefix, simulate_prefix; `scenario_file`
/// and `scenario_overrides` as the replay lines name them, "" = the built-in scenario; the thread
/// count, which changes no sample, left out). Every bad input is a ConfigError: a rule across the
/// scenario and the options (VerifyProblem::Make) is placed at its key's line in the options file.
VerifyProblem MakeVerifyProblem(const Scenario& s, const std::string& config_file,
                                const std::vector<std::string>& option_overrides, const VerifyFlags& flags,
                                const std::string& scenario_file,
                                const std::vector<std::string>& scenario_overrides);

/// What follows the Monte Carlo.
struct Verification {
  VerifySummary summary;
  FalsificationResult falsification;
  LyapunovReport lyapunov;
  nlohmann::json report;  ///< report.json (ReportToJson)
  /// Offsets of the worst case found: the falsifier's when it beat the Monte Carlo's worst
  /// sample; absent when there were no samples. ReplayScenario(p, *worst) is worst_scenario.yaml.
  std::optional<OffsetVector> worst;
  double monte_carlo_worst_score = 0;  ///< score of the Monte Carlo's worst sample (0 without samples)
  double falsification_s = 0, lyapunov_s = 0;  ///< wall times [s]
};

/// Statistics, falsification and Lyapunov check of the Monte-Carlo outcomes (in sample order; the
/// command's checkpoint or the Python module's temporary RecordFile, read in blocks) and the
/// report. `note` receives one line before each long phase ("verify: falsification, ...").
Verification CompleteVerification(const VerifyProblem& p, const OutcomeStore& outcomes,
                                  const std::function<void(const std::string&)>& note = {});

/// samples.csv: its header, one row's cells (empty where not applicable) and the row as written
/// (CellTexts: round-trip numbers).
std::string SamplesCsvHeader();
std::vector<CsvCell> SamplesCsvRow(const VerifyProblem& p, const SampleOutcome& o);
std::vector<std::string> SamplesCsvCells(const VerifyProblem& p, const SampleOutcome& o);

}  // namespace ftq::verify
