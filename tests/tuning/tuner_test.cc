// The tuner end to end on short flights: it finds a known best gain, a fixed seed reproduces the
// run, a resumed run reaches the same best without simulating any point again, diverging
// candidates leave a finite best, the T_max bound holds, and the refinement stage journals too.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <sstream>

#include "ftq/tuning/cost.h"
#include "ftq/tuning/parameter_space.h"
#include "ftq/tuning/tuner.h"
#include "ftq/yaml_fields.h"
#include "test_util.h"

namespace ftq::tuning {
namespace {

using testing::Parse;

/// Two 2 s set-point flights (nominal start and one perturbed start). rho11 trades tracking (ISE
/// falls slowly as ρ11 grows) against torque effort (grows fast): an interior optimum.
constexpr const char* kInterior = R"(
parameters:
  rho11: {lower: 0.5, upper: 100, scale: log, initial: 2}
cost: {weights: {ise_position: 1, control_effort_torque: 0.1}}
scenario_set: {initial: {count: 2, position: 0.2}}
algorithm:
  stages:
    - {name: GN_DIRECT_L, max_evaluations: 25}
    - {name: LN_BOBYQA, max_evaluations: 25, initial_step: 0.05}
)";

/// Two parameters for the resume and seed tests.
constexpr const char* kTwoParameters = R"(
parameters:
  rho11: {lower: 0.5, upper: 100}
  lambda21: {lower: 1, upper: 50}
cost: {weights: {ise_position: 1, control_effort_torque: 0.1}}
scenario_set: {initial: {count: 2, position: 0.2}}
algorithm:
  stages:
    - {name: GN_DIRECT_L, max_evaluations: 20}
    - {name: LN_BOBYQA, max_evaluations: 15, initial_step: 0.05}
)";

TuneResult RunIn(const std::filesystem::path& dir, const TuningSpec& spec, bool resume = false,
                 const std::atomic<bool>* interrupt = nullptr,
                 std::function<void(const TuneProgress&)> progress = {}, int threads = 0) {
  TuneOptions o;
  o.out_dir = dir;
  o.resume = resume;
  o.interrupt = interrupt;
  o.on_progress = std::move(progress);
  o.threads = threads;
  return Tune(testing::ShortScenario(), spec, o);
}

/// history.csv without the elapsed_s column (wall time differs between runs).
std::vector<std::string> HistoryWithoutTime(const std::filesystem::path& dir) {
  std::ifstream in(dir / "history.csv");
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    std::stringstream ss(line);
    std::string cell, out;
    for (int c = 0; std::getline(ss, cell, ','); ++c) {
      if (c != 2) out += cell + ",";
    }
    rows.push_back(out);
  }
  return rows;
}

TEST(Tuner, FindsTheBestGainThatAFineScanFinds) {
  const TuningSpec spec = Parse(kInterior);
  const Scenario base = testing::ShortScenario();
  // The known answer: a 1-D scan of the unit coordinate, 101 points in one batched call.
  const ParameterSpace space(spec, base.gains);
  CandidateEvaluator scan(BuildScenarioSet(base, spec.scenario_set), spec.cost, spec.constraint);
  constexpr int kScan = 101;
  std::vector<CandidateGains> grid;
  for (int i = 0; i < kScan; ++i) {
    const double u = i / double(kScan - 1);
    grid.push_back(space.ToGains(space.ToValues(&u)));
  }
  const std::vector<CandidateResult> costs = scan.Evaluate(grid);
  int best_i = 0;
  for (int i = 0; i < kScan; ++i) {
    ASSERT_EQ(costs[i].status, CandidateStatus::kOk);
    if (costs[i].cost < costs[best_i].cost) best_i = i;
  }
  const double u_star = best_i / double(kScan - 1);
  ASSERT_GT(best_i, 5) << "the optimum should be interior for this test to mean something";
  ASSERT_LT(best_i, kScan - 5);

  const TuneResult r = RunIn(testing::FreshDir(), spec);
  const double u_best = space.ToUnit(r.best.values)[0];
  // Within two scan steps of the scan's minimiser, and at least as good as the grid's best (the
  // tuner searches the continuum).
  constexpr double kUnitTol = 2.0 / (kScan - 1);
  EXPECT_NEAR(u_best, u_star, kUnitTol) << "rho11 = " << r.best.values[0];
  constexpr double kCostRelTol = 1e-9;
  EXPECT_LE(r.best.result.cost, costs[best_i].cost * (1 + kCostRelTol));
  EXPECT_LT(r.best.result.cost, r.initial.result.cost);
  EXPECT_EQ(r.initial.values[0], 2.0);  // the start is evaluated exactly
  EXPECT_EQ(r.best_gains.gains.rho11[1], r.best.values[0]);
  EXPECT_TRUE(r.best_feasible);
  EXPECT_EQ(r.stages.size(), 2u);
  EXPECT_EQ(r.evaluations, r.simulated);
  EXPECT_GT(r.instance_steps, 0);
}

TEST(Tuner, AFixedSeedReproducesTheRunWhateverTheThreads) {
  TuningSpec spec = Parse(kTwoParameters);
  spec.algorithm.stages = {spec.algorithm.stages[0]};
  spec.algorithm.stages[0].algorithm = "GN_CRS2_LM";  // randomised: the seed matters
  spec.algorithm.stages[0].max_evaluations = 30;
  spec.algorithm.seed = 7;
  const auto a = testing::FreshDir("_a"), b = testing::FreshDir("_b"), c = testing::FreshDir("_c");
  const TuneResult ra = RunIn(a, spec);
  const TuneResult rb = RunIn(b, spec, false, nullptr, {}, /*threads=*/1);
  EXPECT_EQ(HistoryWithoutTime(a), HistoryWithoutTime(b));
  EXPECT_EQ(ra.best.values, rb.best.values);
  EXPECT_EQ(ra.best.result.cost, rb.best.result.cost);
  spec.algorithm.seed = 8;
  RunIn(c, spec);
  EXPECT_NE(HistoryWithoutTime(a), HistoryWithoutTime(c)) << "the seed had no effect";
}

TEST(Tuner, DirectSimulatedAheadJournalsWhatOnePointAtATimeJournals) {
  // a DIRECT stage replays NLopt's path and simulates the unknown points ahead of it in batches:
  // the journal, the best and the calls are those of one point per SimulateBatch call
  TuningSpec spec = Parse(kTwoParameters);
  spec.algorithm.stages = {spec.algorithm.stages[0]};
  spec.algorithm.stages[0].max_evaluations = 40;
  const auto one = testing::FreshDir("_one"), eight = testing::FreshDir("_eight"),
             three = testing::FreshDir("_three");
  TuneOptions o;
  o.out_dir = one;
  o.speculative_batch = 1;
  const TuneResult r1 = Tune(testing::ShortScenario(), spec, o);
  o.out_dir = eight;
  o.speculative_batch = 8;
  const TuneResult r8 = Tune(testing::ShortScenario(), spec, o);
  o.out_dir = three;
  o.speculative_batch = 3;
  o.threads = 1;
  const TuneResult r3 = Tune(testing::ShortScenario(), spec, o);
  ASSERT_GT(r1.evaluations, 30);
  EXPECT_EQ(r1.speculative_unused, 0);
  for (const TuneResult* r : {&r8, &r3}) {
    EXPECT_EQ(r->best.values, r1.best.values);
    EXPECT_EQ(r->best.result.cost, r1.best.result.cost);
    EXPECT_EQ(r->objective_calls, r1.objective_calls);
    EXPECT_EQ(r->simulated, r1.simulated);
    EXPECT_EQ(r->stages[0].result, r1.stages[0].result);
  }
  EXPECT_EQ(HistoryWithoutTime(eight), HistoryWithoutTime(one));
  EXPECT_EQ(HistoryWithoutTime(three), HistoryWithoutTime(one));
  // several candidates per SimulateBatch call (that is the point); in 2 dimensions DIRECT's
  // iterations are short, so a batch often runs past one and simulates points the path never
  // reaches (14 of 54 here; about 1 % in the shipped 14-parameter run)
  EXPECT_LT(r8.batch_calls, r1.batch_calls / 3);
  EXPECT_LT(r8.speculative_unused, r8.simulated);
}

TEST(Tuner, ResumeReachesTheSameBestWithoutSimulatingAgain) {
  const TuningSpec spec = Parse(kTwoParameters);
  const auto whole = testing::FreshDir("_whole"), split = testing::FreshDir("_split");
  const TuneResult full = RunIn(whole, spec);
  ASSERT_GT(full.evaluations, 20);

  // Interrupt after 12 objective calls, as SIGINT would: the best so far comes back.
  std::atomic<bool> stop{false};
  const TuneResult first = RunIn(split, spec, false, &stop, [&](const TuneProgress& p) {
    if (p.objective_calls >= 12) stop.store(true);
  });
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.stop_reason, "interrupted");
  EXPECT_LT(first.evaluations, full.evaluations);
  EXPECT_TRUE(std::isfinite(first.best.result.cost));
  EXPECT_LE(first.best.result.cost, first.initial.result.cost);

  const TuneResult second = RunIn(split, spec, /*resume=*/true);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.best.values, full.best.values);
  EXPECT_EQ(second.best.result.cost, full.best.result.cost);
  EXPECT_EQ(second.evaluations, full.evaluations);
  // No point of the first part is simulated again.
  EXPECT_EQ(first.simulated + second.simulated, full.simulated);
  EXPECT_GE(second.journal_hits, first.evaluations);
  EXPECT_EQ(HistoryWithoutTime(split), HistoryWithoutTime(whole));

  // Resuming a finished run simulates nothing.
  const TuneResult third = RunIn(split, spec, true);
  EXPECT_EQ(third.simulated, 0);
  EXPECT_EQ(third.best.result.cost, full.best.result.cost);
}

TEST(Tuner, ResumeAfterAKillLosesOnlyTheEvaluationInFlight) {
  const TuningSpec spec = Parse(kTwoParameters);
  const auto whole = testing::FreshDir("_whole"), killed = testing::FreshDir("_killed");
  const TuneResult full = RunIn(whole, spec);
  // The journal of a run killed after 10 rows, in the middle of writing the 11th.
  {
    std::ifstream in(whole / "history.csv");
    std::ofstream out(killed / "history.csv");
    std::string line;
    for (int i = 0; i <= 10 && std::getline(in, line); ++i) out << line << '\n';
    std::getline(in, line);
    out << line.substr(0, line.size() / 2);
    std::filesystem::copy_file(whole / "tuning_setup.json", killed / "tuning_setup.json");
  }
  const TuneResult resumed = RunIn(killed, spec, true);
  EXPECT_EQ(resumed.best.result.cost, full.best.result.cost);
  EXPECT_EQ(resumed.simulated, full.evaluations - 10);
  EXPECT_EQ(HistoryWithoutTime(killed), HistoryWithoutTime(whole));
}

TEST(Tuner, RefusesANewRunInAnOldDirectoryAndAResumeWithAnotherSetup) {
  TuningSpec spec = Parse(kInterior);
  spec.algorithm.stages = {spec.algorithm.stages[0]};
  spec.algorithm.stages[0].max_evaluations = 3;
  const auto dir = testing::FreshDir();
  RunIn(dir, spec);
  EXPECT_THROW(RunIn(dir, spec), std::runtime_error);
  TuningSpec more = spec;
  more.algorithm.stages[0].max_evaluations = 6;  // budgets may grow on resume
  EXPECT_EQ(RunIn(dir, more, true).simulated, 3);
  TuningSpec other = spec;
  other.cost.weights = {{"ise_position", 2.0}};
  EXPECT_THROW(RunIn(dir, other, true), std::runtime_error);
}

TEST(Tuner, DivergingCandidatesStillLeaveAFiniteBest) {
  // Most of [0.001, 30] for ρ21 cannot hold the attitude: those candidates diverge.
  const TuningSpec spec = Parse(R"(
parameters: {rho21: {lower: 0.001, upper: 30}}
cost: {weights: {ise_position: 1}, divergence_penalty: 1000}
scenario_set: {initial: {count: 2, position: 0.2}}
algorithm: {stages: [{name: GN_DIRECT_L, max_evaluations: 20}]}
)");
  const auto dir = testing::FreshDir();
  const TuneResult r = RunIn(dir, spec);
  std::ifstream in(dir / "history.csv");
  int diverged = 0;
  for (std::string line; std::getline(in, line);) diverged += line.find(",diverged,") != std::string::npos;
  EXPECT_GT(diverged, 3);
  EXPECT_TRUE(std::isfinite(r.best.result.cost));
  EXPECT_EQ(r.best.result.status, CandidateStatus::kOk);
  EXPECT_LT(r.best.result.cost, 1000.0);
}

constexpr const char* kTmax = R"(
ties: {attitude_equals_position: true}
parameters:
  beta_att: {lower: 1, upper: 300}
  mu: {lower: 1.01, upper: 1.5, scale: linear}
  nu: {lower: 0.6, upper: 0.99, scale: linear}
cost: {weights: {ise_position: 1}}
scenario_set: {initial: {count: 1}}
constraint: {t_max: 60}
algorithm: {stages: [{name: GN_DIRECT_L, max_evaluations: 40}]}
)";

TEST(Tuner, TheTmaxBoundHoldsForTheBest) {
  const TuningSpec spec = Parse(kTmax);
  const TuneResult r = RunIn(testing::FreshDir(), spec);
  EXPECT_EQ(r.initial.result.status, CandidateStatus::kInfeasible);  // Table 1: T_max ≈ 4.4e3 s
  ASSERT_TRUE(r.best_feasible);
  const FixedTimeBounds b = ComputeFixedTimeBounds(r.best_gains.gains);
  EXPECT_LE(std::max(b.attitude.T_max, b.position.T_max), 60.0);
  EXPECT_EQ(r.best.result.t_max_s, std::max(b.attitude.T_max, b.position.T_max));
  // Barrier: infeasible candidates are journaled but never simulated (one instance, 2000 steps).
  EXPECT_LT(r.instance_steps, r.evaluations * 2000);
}

TEST(Tuner, TheTmaxBoundAsAnNloptConstraint) {
  TuningSpec spec = Parse(kTmax);
  spec.constraint.method = ConstraintMethod::kNlopt;
  spec.algorithm.stages[0].algorithm = "LN_COBYLA";
  spec.algorithm.stages[0].max_evaluations = 40;
  spec.parameters[0].initial = 100;  // a feasible start: β = 100, μ = 1.3, ν = 0.7
  spec.parameters[1].initial = 1.3;
  spec.parameters[2].initial = 0.7;
  const TuneResult r = RunIn(testing::FreshDir(), spec);
  ASSERT_TRUE(r.best_feasible);
  const FixedTimeBounds b = ComputeFixedTimeBounds(r.best_gains.gains);
  EXPECT_LE(std::max(b.attitude.T_max, b.position.T_max), 60.0);
  EXPECT_LE(r.best.result.cost, r.initial.result.cost);
}

TEST(Tuner, RefinementImprovesTheLeastSquaresCostAndResumesFromItsStore) {
  TuningSpec spec = Parse(std::string(kTwoParameters) +
                          "refine: {enabled: true, max_iterations: 2, sample_interval_s: 0.05}\n");
  spec.algorithm.stages[0].max_evaluations = 8;
  spec.algorithm.stages[1].max_evaluations = 4;
  const auto dir = testing::FreshDir();
  const TuneResult r = RunIn(dir, spec);
  ASSERT_TRUE(r.refine.ran);
  EXPECT_GT(r.refine.jacobians, 0);
  EXPECT_LE(r.refine.ls_cost_after, r.refine.ls_cost_before);
  EXPECT_TRUE(std::isfinite(r.refine_cost_after));
  EXPECT_LE(r.best.result.cost, r.refine_cost_before);
  std::ifstream in(dir / "history.csv");
  int refine_rows = 0;
  for (std::string line; std::getline(in, line);) refine_rows += line.find(",refine,") != std::string::npos;
  EXPECT_GE(refine_rows, 4);  // one Jacobian: 2p = 4 new points around the start
  EXPECT_EQ(r.resimulated_for_residuals, 1);  // its start point: journaled, but without residuals
  const TuneResult again = RunIn(dir, spec, true);
  EXPECT_EQ(again.simulated, 0);
  EXPECT_EQ(again.resimulated_for_residuals, 0);
  EXPECT_EQ(again.instance_steps, 0);
  EXPECT_EQ(again.refine.u, r.refine.u);
  EXPECT_EQ(again.refine.ls_cost_after, r.refine.ls_cost_after);
}

TEST(Tuner, MultistartWithALocalSubAlgorithmRuns) {
  TuningSpec spec = Parse(kTwoParameters);
  spec.algorithm.stages.resize(1);
  spec.algorithm.stages[0].algorithm = "G_MLSL_LDS";
  spec.algorithm.stages[0].local_algorithm = "LN_BOBYQA";
  spec.algorithm.stages[0].local_max_evaluations = 8;
  spec.algorithm.stages[0].max_evaluations = 30;
  const TuneResult r = RunIn(testing::FreshDir(), spec);
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_EQ(r.stages[0].algorithm, "G_MLSL_LDS");
  EXPECT_EQ(r.stages[0].result, "MAXEVAL_REACHED");
  EXPECT_EQ(r.stages[0].objective_calls, 30);
  EXPECT_LT(r.best.result.cost, r.initial.result.cost);
}

TEST(Tuner, ASampleIntervalThatDoesNotFitTheStepIsBadInput) {
  TuningSpec spec = Parse(std::string(kInterior) + "refine: {enabled: true, sample_interval_s: 0.0015}\n");
  EXPECT_THROW(RunIn(testing::FreshDir(), spec), ConfigError);
}

}  // namespace
}  // namespace ftq::tuning

namespace ftq::tuning {
namespace {

TEST(Tuner, TunesABaselineByItsOwnGainNames) {
  // the pid law tuned by its own gains; T_max does not exist for it (journal: t_max_s = 0)
  const TuningSpec spec = testing::Parse(R"(
parameters:
  kp_pos: {lower: 0.5, upper: 20, scale: log, initial: 1}
  kd_att: {lower: 5, upper: 60, initial: 36}
cost: {weights: {ise_position: 1, control_effort_torque: 0.1}}
scenario_set: {initial: {count: 2, position: 0.2}}
algorithm:
  stages:
    - {name: GN_DIRECT_L, max_evaluations: 12}
)");
  Scenario s = testing::ShortScenario();
  s.controller.type = ControllerType::kPid;
  TuneOptions o;
  o.out_dir = testing::FreshDir();
  const TuneResult r = Tune(s, spec, o);
  EXPECT_LT(r.best.result.cost, r.initial.result.cost);
  EXPECT_EQ(r.best_gains.pid.kp_pos[0], r.best.values[0]);
  EXPECT_EQ(r.best_gains.pid.kd_att[2], r.best.values[1]);
  EXPECT_EQ(r.best.result.t_max_s, 0.0);
  // a T_max constraint on a controller without a bound is bad input
  TuningSpec bounded = spec;
  bounded.constraint.bound_s = 100.0;
  o.out_dir = testing::FreshDir("_bounded");
  EXPECT_THROW(Tune(s, bounded, o), ConfigError);
  // and an ftbnn gain in a pid scenario is refused with both types named
  const TuningSpec wrong = testing::Parse("parameters:\n  rho11: {lower: 1, upper: 50}\n");
  o.out_dir = testing::FreshDir("_wrong");
  EXPECT_THROW(Tune(s, wrong, o), ConfigError);
}

}  // namespace
}  // namespace ftq::tuning
