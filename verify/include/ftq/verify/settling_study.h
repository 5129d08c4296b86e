// Monte-Carlo verification of the fixed-time claim (issue 5, items 3 and 4; issue 10).
//
// Every sample is the scenario with its initial plant state offset by SampleOffsets(seed, index),
// simulated on the batched path (SimulateBatch) in chunks; the core measures the settling times of
// SPEC §6 on the fly at every RK4 step (BatchProblem::settling), so nothing is recorded.
//
// Per subsystem s ∈ {position (ξ1, λ gains), attitude (Z1, ρ gains)}, for each bound B of SPEC §5a
// (printed T_max, corrected T_max, T*; BoundKind) with T_s = B of that subsystem and the horizon
// h = t_end − t_start, a sample's verdict against B is
//   settled, t_s ≤ T_s                 → holds
//   settled, t_s > T_s                 → violation
//   not settled, h ≥ T_s               → violation (it should have settled within the horizon)
//   not settled, h < T_s               → inconclusive (the horizon cannot decide)
//   diverged                           → violation (or inconclusive with diverged_is_violation off)
// and the sample's verdict is a violation if either subsystem's is, else inconclusive if either
// subsystem's is, else holds. `verdicts` holds all three; the one against options.bound (default
// printed, VerifyProblem::verdict) drives the summary line and the falsifier. Settling times are
// relative to t_start. With settling.min_dwell > 0 a subsystem whose t_s lies less than min_dwell
// before t_end counts as not settled.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <type_traits>
#include <map>
#include <string>
#include <vector>

#include "ftq/fixed_time_bound.h"
#include "ftq/monte_carlo.h"
#include "ftq/params.h"
#include "ftq/record_store.h"
#include "ftq/simulate.h"
#include "ftq/statistics.h"
#include "ftq/verify/verify_options.h"

namespace ftq::verify {

enum class SampleStatus { kSettled, kNotSettled, kDiverged };
/// kNoBound: the controller has no T_max (pid, se3, μ = ν = 1; SPEC §7), so there is nothing to
/// hold the settling time against; the settling statistics are measured all the same.
enum class Verdict { kHolds, kViolation, kInconclusive, kNoBound };
const char* StatusName(SampleStatus s);   ///< "settled", "not_settled", "diverged"
const char* VerdictName(Verdict v);       ///< "holds", "violation", "inconclusive", "no_bound"

/// One verdict per bound, indexed by BoundKind (printed, corrected, tight).
using BoundVerdicts = std::array<Verdict, kBoundKinds.size()>;

struct SubsystemOutcome {
  bool settled = false;
  double settling_time = 0.0;  ///< t_s − t_start [s], meaningful when settled
  BoundVerdicts verdicts{};    ///< against each bound
};

struct SampleOutcome {
  long long index = 0;
  int shell = -1;                      ///< shell of the sample, −1 in box mode
  OffsetVector offsets{};              ///< Δ = (Δp, Δv, ΔΘ, ΔΩ) added to the scenario's initial state
  std::uint64_t stream = 0;            ///< Instance::noise_stream of the run (the sample index)
  double initial_position_error = 0;  ///< ‖ξ1(t_start)‖ = ‖p(0) − p_d(t_start)‖ [m]
  SampleStatus status = SampleStatus::kSettled;
  double diverged_at = 0.0;            ///< [s] absolute, when diverged
  DivergenceCause cause = DivergenceCause::kNone;
  double cause_value = 0.0;
  SubsystemOutcome position, attitude;
  BoundVerdicts verdicts{};           ///< against each bound
  Metrics metrics;                    ///< of the run (for the result record)
  /// Badness, larger is worse, finite: settled → max_s t_s,s · T_min / T_s ∈ [0, h], T_s the
  /// subsystem's selected bound (options.bound) and T_min the smaller of the two: the settling time
  /// measured against its own bound (max(t_s,pos, t_s,att) when both subsystems share the bound, as
  /// for Table 1 gains);
  /// not settled → h + (number of unsettled subsystems) + 0.999 max‖ξ1‖/max_position_error
  ///   ∈ [h + 1, h + 3) (graded by how far the run strayed, a slope for the falsifier);
  /// diverged → h + 3 + (t_end − t_div)/h ∈ [h + 3, h + 4] (earlier is worse).
  /// The worst sample maximises it, and so does the falsifier.
  double score = 0.0;
};

/// What every sample shares: the scenario, the options, T_max of both subsystems.
struct VerifyProblem {
  Scenario scenario;
  VerifyOptions options;
  FixedTimeBounds bounds;  ///< zero when the controller has no bound (no_bound)
  std::string no_bound;    ///< why the controller has no T_max (NoBoundReason); "" = it has one
  bool has_bound() const { return no_bound.empty(); }
  /// The verdict against options.bound, of a sample or of one of its subsystems.
  Verdict verdict(const BoundVerdicts& v) const { return v[static_cast<size_t>(options.bound)]; }
  double horizon = 0.0;  ///< t_end − t_start [s]
  /// The engine's model: the scenario, the initial-state sampling, seed, settling tolerances, chunk.
  MonteCarloModel model;
  /// Command lines of the replay records: `replay_prefix` + " --replay I --out replay-I" rebuilds
  /// sample I; `simulate_prefix` + " --set initial.…" any other outcome (the falsifier's). The
  /// command sets them; they must not hold anything that differs between equivalent runs.
  std::string replay_prefix = "ftquad verify";
  std::string simulate_prefix = "ftquad simulate";
  /// Validates both, computes the bounds; throws FieldError (options or scenario paths) when a
  /// sample could start beyond the divergence angle.
  static VerifyProblem Make(const Scenario& scenario, const VerifyOptions& options);
};

/// One batch of instances (no recording) with the settling tolerances of the options: the scenario
/// with the initial state offset by offsets[i]; streams[i] is that instance's stream of random
/// disturbances (Instance::noise_stream): the sample index, so that with the scenario's
/// `disturbances` every sample has its own realisation, replayable from (seed, index).
BatchProblem MakeBatch(const VerifyProblem& p, const std::vector<OffsetVector>& offsets,
                       const std::vector<std::uint64_t>& streams);
/// Status, settling times, verdicts and score of one simulated run.
SampleOutcome Classify(const VerifyProblem& p, const InstanceResult& r, const OffsetVector& offsets,
                       long long index, std::uint64_t stream = 0);
/// Simulates offsets on the batched path and classifies them (indices are −1 − position).
std::vector<SampleOutcome> EvaluateOffsets(const VerifyProblem& p, const std::vector<OffsetVector>& offsets,
                                           const std::vector<std::uint64_t>& streams, int threads);

using ProgressFn = std::function<void(long long done, long long total)>;
/// Samples 0..N−1, in chunks of options.chunk; identical for any thread count.
std::vector<SampleOutcome> RunSettlingStudy(const VerifyProblem& p, const ProgressFn& progress = {});
/// Samples [begin, end) only (an MPI rank's shard): the same outcomes as the corresponding slice of
/// RunSettlingStudy, since every sample is a function of (seed, index) and SimulateBatch's results do
/// not depend on how instances are grouped. `progress` gets counts within the range.
std::vector<SampleOutcome> RunSettlingStudyRange(const VerifyProblem& p, long long begin, long long end,
                                              const ProgressFn& progress = {});
/// Samples [begin, end) handed to `sink` in index order as each chunk completes: nothing is held
/// but the engine's chunk (what RunSettlingStudyRange collects).
void StreamSettlingStudy(const VerifyProblem& p, long long begin, long long end,
                      const std::function<void(const SampleOutcome&)>& sink, const ProgressFn& progress = {});
static_assert(std::is_trivially_copyable_v<SampleOutcome>, "outcomes are gathered across ranks as bytes");
/// The outcomes of a run, in memory or streamed from the checkpoint (ftq/record_store.h): the
/// reductions below read them in index order and keep a few doubles per sample, never every outcome.
using OutcomeStore = RecordStore<SampleOutcome>;

/// The verdicts against one bound, over all samples.
struct BoundSummary {
  double position_s = 0.0, attitude_s = 0.0;  ///< the bound of each subsystem [s]
  long long holds = 0, violations = 0, inconclusive = 0;
  long long position_violations = 0, attitude_violations = 0;
  /// Clopper–Pearson upper bound on P(violation) over the conclusive samples (n = samples −
  /// inconclusive, k = violations); and conservatively with every inconclusive sample counted as a
  /// violation (n = samples, k = violations + inconclusive).
  double violation_upper_bound = 1.0, violation_upper_bound_conservative = 1.0;
  double violation_lower_bound = 0.0;  ///< one-sided lower bound over the conclusive samples
  /// From which initial error on the bound is violated: the smallest ‖ξ1(t_start)‖ of a violating
  /// sample (and that sample's position in the outcome list); empty when none violates.
  std::optional<double> first_violation_initial_error;
  long long first_violation = -1;
  /// The smallest shell with a violation (shell mode), −1 when none or in box mode.
  int first_violation_shell = -1;
  /// Samples with ‖ξ1(0)‖ ≥ first_violation_initial_error; every violation is among them, so
  /// violations / samples_from_first_violation is the violated fraction from that error on.
  long long samples_from_first_violation = 0;
};

struct SubsystemSummary {
  long long settled = 0, not_settled = 0;
  long long violations = 0, inconclusive = 0;  ///< against options.bound
  Stats settling;  ///< over the samples whose subsystem settled
};

struct VerifySummary {
  BoundKind bound = BoundKind::kPrinted;  ///< options.bound: the summary line's
  std::array<BoundSummary, kBoundKinds.size()> by_bound;  ///< indexed by BoundKind
  const BoundSummary& selected() const { return by_bound[static_cast<size_t>(bound)]; }
  long long samples = 0;
  long long settled = 0;      ///< both subsystems settled
  long long not_settled = 0;  ///< ran to t_end, some subsystem not settled
  long long diverged = 0;
  Stats settling;  ///< max(t_s,pos, t_s,att) over the settled samples
  SubsystemSummary position, attitude;
  /// Zero-violation samples that certify P ≤ ε at the confidence (options.statistics).
  long long samples_needed = 0;
  long long worst = -1;          ///< position in the outcome list of the largest score
  std::map<std::string, long long> divergence_causes;  ///< CauseName → count
};
VerifySummary Summarize(const VerifyProblem& p, const OutcomeStore& outcomes);

}  // namespace ftq::verify
