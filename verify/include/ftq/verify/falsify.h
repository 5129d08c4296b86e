// Falsification (issue 5, item 5): search the initial-condition box for the sample that settles
// last (or does not settle, or diverges), started from the worst Monte-Carlo samples.
//
// Two layers:
//  - MaximizeFromStarts: a generic box search. Each start runs one derivative-free NLopt local
//    search on the unit box [−1, 1]^d, maximising a caller's objective; starts are independent and
//    run in parallel, so the result does not depend on the thread count. The objective must be
//    thread-safe; an exception inside it never reaches NLopt: the point scores kFailedValue and is
//    counted in `failed`.
//  - FalsifySettling: the objective is SampleOutcome::score of one simulated run (batched path, so a
//    found case replays exactly with `ftquad simulate`); the search dimensions are the offsets with
//    a non-zero half-width, Δ_d = u_d h_d (in shell mode the position box is [−shell_max, shell_max]³).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ftq/verify/settling_study.h"

namespace ftq::verify {

/// Score of an evaluation that threw: below every score a simulation can produce.
inline constexpr double kFailedValue = -1e30;

struct BoxSearchRun {
  std::vector<double> start, best;  ///< unit-box coordinates
  double start_value = 0.0, best_value = 0.0;
  int evaluations = 0;  ///< objective calls, the start included
  int failed = 0;       ///< calls that threw
  std::string stop;     ///< NLopt's result ("MAXEVAL_REACHED", "XTOL_REACHED", ...)
};

using BoxObjective = std::function<double(const std::vector<double>& unit_point)>;

/// One local search per start (each of dimension d = start.size(), all equal).
std::vector<BoxSearchRun> MaximizeFromStarts(const BoxObjective& objective,
                                             const std::vector<std::vector<double>>& starts,
                                             const FalsificationOptions& options, int threads = 0);
/// The same with one objective per start (objectives[i] for starts[i]).
std::vector<BoxSearchRun> MaximizeFromStarts(const std::vector<BoxObjective>& objectives,
                                             const std::vector<std::vector<double>>& starts,
                                             const FalsificationOptions& options, int threads = 0);

struct FalsificationRun {
  long long start_sample = -1;  ///< Monte-Carlo index the search started from
  BoxSearchRun search;
  SampleOutcome best;           ///< the best point found, simulated and classified again
};

struct FalsificationResult {
  std::vector<int> dims;             ///< offset indices searched (non-zero half-width)
  std::vector<FalsificationRun> runs;
  int best_run = -1;                 ///< run with the largest best score (−1: no run)
  long long simulations = 0;         ///< every simulation the search made
  long long failed = 0;
};

/// Starts from the `options.falsification.starts` largest scores of `monte_carlo`.
FalsificationResult FalsifySettling(const VerifyProblem& p, const OutcomeStore& monte_carlo);

}  // namespace ftq::verify
