// The tuner: evaluates the starting gains, runs the NLopt stages of the tuning file one after the
// other (each local stage starting from the best point so far), optionally refines with Ceres,
// and journals every simulated candidate (journal.h) so that a run can be resumed.
//
// Reproducibility: NLopt's generator is reseeded with nlopt_srand(seed + stage) before each stage,
// the objective is a deterministic function of the point, and journal hits return the cost that
// was written with round-trip precision, so a resumed run retraces the same points and reaches
// the same best as an uninterrupted one (time budgets excepted).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ftq/params.h"
#include "ftq/tuning/journal.h"
#include "ftq/tuning/parameter_space.h"
#include "ftq/tuning/refine.h"
#include "ftq/tuning/tuning_spec.h"

namespace ftq::tuning {

struct TuneProgress {
  long long objective_calls = 0;  ///< this run, journal hits included
  long long budget = 0;           ///< 1 + Σ stage max_evaluations (+ refinement estimate)
  long long evaluations = 0;      ///< rows in history.csv
  double best_cost = 0;
  double cost = 0;                ///< of the candidate this call evaluated (a refinement batch: its last)
  double elapsed_s = 0;           ///< this process
  std::string stage;
};

struct TuneOptions {
  std::filesystem::path out_dir;  ///< history.csv, residuals.bin and tuning_setup.json go here
  bool resume = false;            ///< continue the run in out_dir
  int threads = 0;                ///< SimulateBatch threads, 0 = all cores (results do not depend on it)
  /// Set (e.g. by a SIGINT handler) to stop cleanly: the current NLopt stage is force-stopped at
  /// its next objective call and the best so far is returned.
  const std::atomic<bool>* interrupt = nullptr;
  /// After every objective call; in a DIRECT stage after every batch of simulated points.
  std::function<void(const TuneProgress&)> on_progress;
  /// Points a DIRECT stage simulates in one SimulateBatch call: NLopt's path is replayed and the
  /// unknown points ahead of it are simulated together (tuner.cc, RunSpeculativeStage). The journal
  /// and every result are the same for any value (1 = one point per call); only the work ahead
  /// that the path never reaches depends on it. 8 candidates of the shipped 16-instance set are 8
  /// blocks of 16 lanes, 4 per core on 2 cores. Not tied to the thread count, so that the
  /// simulated work is the same on any machine.
  int speculative_batch = 8;
};

struct StageSummary {
  std::string algorithm;
  std::string result;        ///< NLopt's result code ("MAXEVAL_REACHED", "FORCED_STOP", ...)
  long long objective_calls = 0;
  long long simulated = 0;   ///< new journal rows
  double best_cost = 0;      ///< best feasible cost after the stage
};

struct TuneResult {
  std::string stop_reason;   ///< "interrupted", "max_time_s", or the last stage's result
  bool interrupted = false;
  std::vector<std::string> parameter_names;
  JournalEntry initial;      ///< the starting gains (evaluation 1)
  JournalEntry best;         ///< lowest cost among feasible candidates (the first on ties)
  bool best_feasible = false;  ///< false when no candidate met the T_max bound
  CandidateGains initial_gains, best_gains;  ///< every block; the scenario's type is the tuned one
  long long evaluations = 0;     ///< rows in history.csv (all runs of this directory)
  long long objective_calls = 0;  ///< this run, journal hits included
  long long simulated = 0;        ///< candidates simulated by this run
  long long journal_hits = 0;     ///< candidates answered from the journal by this run
  /// journaled candidates simulated again by this run because the refinement needed their residual
  /// vectors and DIR/residuals.bin did not have them (its start point, or a store that was removed)
  long long resimulated_for_residuals = 0;
  /// candidates a DIRECT stage simulated ahead of NLopt's path that the path never reached (they are
  /// not journaled; see tuner.cc, RunSpeculativeStage)
  long long speculative_unused = 0;
  long long instance_steps = 0;   ///< RK4 instance-steps simulated by this run
  long long batch_calls = 0;      ///< SimulateBatch calls of this run
  double simulation_s = 0;        ///< wall time inside SimulateBatch, this run
  double run_s = 0;               ///< wall time of this run
  double elapsed_s = 0;           ///< wall time summed over the runs of this directory
  int instances = 0;              ///< scenario-set size
  std::vector<StageSummary> stages;
  RefineSummary refine;
  double refine_cost_before = 0, refine_cost_after = 0;  ///< tuning cost at the refinement's ends
};

/// Runs the tuning described by `spec` on the scenario set built from `base`. Throws ConfigError
/// for an unusable configuration (a start value outside its bounds, an algorithm NLopt rejects)
/// and std::runtime_error for journal I/O; never for numerical outcomes.
TuneResult Tune(const Scenario& base, const TuningSpec& spec, const TuneOptions& options);

/// The rules that involve both files (refine.sample_interval_s against the scenario's dt); Tune()
/// checks them too, a command calls this before it opens its output directory. Throws ConfigError.
void CheckTuningAgainstScenario(const Scenario& base, const TuningSpec& spec);

}  // namespace ftq::tuning
