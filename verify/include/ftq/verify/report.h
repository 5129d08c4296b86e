// report.json of `ftquad verify` (fields documented in docs/verify-reference.md) and the pieces
// that replay a sample exactly.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "ftq/verify/falsify.h"
#include "ftq/verify/lyapunov.h"
#include "ftq/verify/settling_study.h"

namespace ftq::verify {

/// The scenario whose initial state is that of the sample: `ftquad simulate --scenario` on its YAML
/// (ScenarioToYaml writes 17 significant digits) reproduces the run bit for bit.
Scenario ReplayScenario(const VerifyProblem& p, const OffsetVector& offsets);
/// "initial.position=[..]" and the like: the same replay as --set overrides of the scenario file.
std::vector<std::string> ReplayOverrides(const VerifyProblem& p, const OffsetVector& offsets);

/// One sample: index, shell, offsets, initial state, status, settling times, verdicts, score.
nlohmann::json OutcomeToJson(const VerifyProblem& p, const SampleOutcome& o);

struct Timing {
  double monte_carlo_s = 0, falsification_s = 0, lyapunov_s = 0;
  int threads = 0;
  int ranks = 1;
};

/// The whole report; `falsification` and `lyapunov` may be null (not run). It holds no wall time,
/// so it is byte-identical for any thread or MPI rank count (timings: TimingToJson, run.json).
nlohmann::json ReportToJson(const VerifyProblem& p, const OutcomeStore& outcomes, const VerifySummary& s,
                            const FalsificationResult* falsification, const LyapunovReport* lyapunov);
nlohmann::json TimingToJson(const Timing& timing);

}  // namespace ftq::verify
