// The settling study (verify's front end of the Monte-Carlo engine): verdicts, determinism for a
// seed, equality across thread counts, replay of one sample alone, summary counts.
#include <gtest/gtest.h>

#include <tuple>

#include "ftq/scenario_io.h"
#include "ftq/verify/settling_study.h"
#include "ftq/verify/report.h"

namespace ftq::verify {
namespace {

Scenario Regulation(double t_end) {
  Scenario s = DefaultScenario();
  s.trajectory.type = TrajectoryType::kSetpoint;
  s.simulation.t_end = t_end;
  return s;
}

VerifyOptions SmallOptions(long long samples) {
  VerifyOptions o;
  o.samples = samples;
  o.seed = 5;
  o.chunk = 8;  // several chunks even in a small run
  o.falsification.starts = 0;
  o.lyapunov.runs = 0;
  return o;
}

InstanceResult FakeRun(bool pos_settled, double t_pos, bool att_settled, double t_att) {
  InstanceResult r;
  r.metrics.position_settled = pos_settled;
  r.metrics.settling_time_position = t_pos;
  r.metrics.attitude_settled = att_settled;
  r.metrics.settling_time_attitude = t_att;
  return r;
}

TEST(Classify, VerdictsAgainstTmax) {
  // μ = 5/3, ν = 3/5: T_max = 54.23 s for both subsystems; horizon 100 s ≥ T_max.
  Scenario s = Regulation(100.0);
  s.gains.mu = 5.0 / 3.0;
  s.gains.nu = 0.6;
  const VerifyProblem p = VerifyProblem::Make(s, SmallOptions(1));
  ASSERT_NEAR(p.bounds.position.T_max, 54.231, 1e-3);
  const OffsetVector zero{};

  SampleOutcome o = Classify(p, FakeRun(true, 3.0, true, 1.5), zero, 0);
  EXPECT_EQ(o.status, SampleStatus::kSettled);
  EXPECT_EQ(p.verdict(o.verdicts), Verdict::kHolds);
  EXPECT_EQ(o.score, 3.0);

  o = Classify(p, FakeRun(true, 60.0, true, 1.0), zero, 1);  // settled after T_max
  EXPECT_EQ(p.verdict(o.position.verdicts), Verdict::kViolation);
  EXPECT_EQ(p.verdict(o.verdicts), Verdict::kViolation);

  o = Classify(p, FakeRun(false, 0.0, true, 1.0), zero, 2);  // never settles although h ≥ T_max
  EXPECT_EQ(o.status, SampleStatus::kNotSettled);
  EXPECT_EQ(p.verdict(o.verdicts), Verdict::kViolation);
  EXPECT_EQ(o.score, p.horizon + 1.0);  // max‖ξ1‖ = 0: the bottom of its band
  InstanceResult strayed = FakeRun(false, 0.0, false, 0.0);
  strayed.metrics.max_position = 50.0;  // half of max_position_error = 100 m
  EXPECT_NEAR(Classify(p, strayed, zero, 2).score, p.horizon + 2.0 + 0.999 * 0.5, 1e-12);

  InstanceResult div = FakeRun(false, 0.0, false, 0.0);
  div.status = Status::kDiverged;
  div.diverged_at = 25.0;
  div.cause = DivergenceCause::kAttitudeLimit;
  o = Classify(p, div, zero, 3);
  EXPECT_EQ(o.status, SampleStatus::kDiverged);
  EXPECT_EQ(p.verdict(o.verdicts), Verdict::kViolation);
  EXPECT_GT(o.score, p.horizon + 3.0);
  VerifyProblem lenient = p;
  lenient.options.statistics.diverged_is_violation = false;
  EXPECT_EQ(p.verdict(Classify(lenient, div, zero, 3).verdicts), Verdict::kInconclusive);

  // Horizon shorter than T_max: a run that does not settle decides nothing.
  const VerifyProblem short_p = VerifyProblem::Make(Regulation(20.0), SmallOptions(1));
  o = Classify(short_p, FakeRun(false, 0.0, true, 1.0), zero, 4);
  EXPECT_EQ(short_p.verdict(o.verdicts), Verdict::kInconclusive);
  o = Classify(short_p, FakeRun(true, 2.0, true, 19.0), zero, 5);
  EXPECT_EQ(short_p.verdict(o.verdicts), Verdict::kHolds);  // 19 s ≪ T_max = 4389 s
}

// SPEC §5a, §6: a verdict against each bound. μ = 5/3, ν = 3/5: printed T_max = 54.23 s, corrected
// 54.94 s, T* = 20.88 s (both subsystems), horizon 100 s.
TEST(Classify, VerdictsAgainstEachBound) {
  Scenario s = Regulation(100.0);
  s.gains.mu = 5.0 / 3.0;
  s.gains.nu = 0.6;
  VerifyOptions opt = SmallOptions(1);
  const VerifyProblem p = VerifyProblem::Make(s, opt);
  constexpr auto kP = static_cast<size_t>(BoundKind::kPrinted);
  constexpr auto kC = static_cast<size_t>(BoundKind::kCorrected);
  constexpr auto kT = static_cast<size_t>(BoundKind::kTight);
  const OffsetVector zero{};
  SampleOutcome o = Classify(p, FakeRun(true, 30.0, true, 1.0), zero, 0);  // T* < 30 s < T_max
  EXPECT_EQ(o.verdicts[kP], Verdict::kHolds);
  EXPECT_EQ(o.verdicts[kC], Verdict::kHolds);
  EXPECT_EQ(o.verdicts[kT], Verdict::kViolation);
  EXPECT_EQ(o.position.verdicts[kT], Verdict::kViolation);
  EXPECT_EQ(o.attitude.verdicts[kT], Verdict::kHolds);
  EXPECT_EQ(p.verdict(o.verdicts), Verdict::kHolds);  // default: the printed bound is selected
  o = Classify(p, FakeRun(true, 1.0, true, 54.5), zero, 1);  // printed 54.23 < 54.5 < corrected 54.94
  EXPECT_EQ(o.verdicts[kP], Verdict::kViolation);
  EXPECT_EQ(o.verdicts[kC], Verdict::kHolds);
  EXPECT_EQ(p.verdict(o.attitude.verdicts), Verdict::kViolation);
  // A horizon between T* and T_max: not settled violates T* only.
  s.simulation.t_end = 30.0;
  const VerifyProblem mid = VerifyProblem::Make(s, opt);
  o = Classify(mid, FakeRun(false, 0.0, true, 1.0), zero, 2);
  EXPECT_EQ(o.verdicts[kP], Verdict::kInconclusive);
  EXPECT_EQ(o.verdicts[kT], Verdict::kViolation);
  // --bound tight: the selected verdict follows it.
  opt.bound = BoundKind::kTight;
  const VerifyProblem tight = VerifyProblem::Make(s, opt);
  EXPECT_EQ(tight.verdict(Classify(tight, FakeRun(false, 0.0, true, 1.0), zero, 2).verdicts),
            Verdict::kViolation);
}

// The falsifier's objective for a settled run measures each settling time against its subsystem's
// selected bound: with different bounds per subsystem the one closer to its bound scores higher.
TEST(Classify, SettledScoreIsRelativeToTheSelectedBound) {
  Scenario s = Regulation(100.0);
  s.gains.mu = 5.0 / 3.0;
  s.gains.nu = 0.6;
  s.gains.lambda22 = {1.0, 3.0, 3.0};  // position bounds: T_max 115.57 s, T* 50.43 s
  s.gains.beta_pos = {2.0, 7.0, 7.0};
  VerifyOptions opt = SmallOptions(1);
  for (BoundKind b : kBoundKinds) {
    opt.bound = b;
    const VerifyProblem p = VerifyProblem::Make(s, opt);
    const double tp = p.bounds.position.Time(b), ta = p.bounds.attitude.Time(b);
    ASSERT_GT(tp, ta);
    const SampleOutcome o = Classify(p, FakeRun(true, 10.0, true, 8.0), OffsetVector{}, 0);
    EXPECT_DOUBLE_EQ(o.score, std::max(10.0 * ta / tp, 8.0)) << BoundKindName(b);
  }
}

TEST(Classify, MinimumDwellBeforeTheEnd) {
  VerifyOptions o = SmallOptions(1);
  o.settling.min_dwell = 1.0;
  const VerifyProblem p = VerifyProblem::Make(Regulation(20.0), o);
  const SampleOutcome late = Classify(p, FakeRun(true, 19.5, true, 2.0), OffsetVector{}, 0);
  EXPECT_FALSE(late.position.settled);  // inside for the last 0.5 s only
  EXPECT_EQ(late.status, SampleStatus::kNotSettled);
  EXPECT_TRUE(Classify(p, FakeRun(true, 19.0, true, 2.0), OffsetVector{}, 0).position.settled);
}

TEST(Classify, SettlingTimesAreRelativeToTStart) {
  Scenario s = Regulation(12.0);
  s.simulation.t_start = 2.0;
  const VerifyProblem p = VerifyProblem::Make(s, SmallOptions(1));
  const SampleOutcome o = Classify(p, FakeRun(true, 5.0, true, 2.0), OffsetVector{}, 0);
  EXPECT_EQ(o.position.settling_time, 3.0);
  EXPECT_EQ(o.attitude.settling_time, 0.0);
}

TEST(MonteCarlo, DeterministicForASeedAndAcrossThreadCounts) {
  VerifyOptions o = SmallOptions(24);
  o.sampling.position = {0.5, 0.5, 0.5};
  o.threads = 1;
  const VerifyProblem p1 = VerifyProblem::Make(Regulation(2.0), o);
  const std::vector<SampleOutcome> a = RunSettlingStudy(p1);
  o.threads = 2;
  o.chunk = 24;  // and the chunking does not matter either
  const VerifyProblem p2 = VerifyProblem::Make(Regulation(2.0), o);
  const std::vector<SampleOutcome> b = RunSettlingStudy(p2);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].index, static_cast<long long>(i));
    EXPECT_EQ(a[i].offsets, b[i].offsets);
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_EQ(a[i].position.settling_time, b[i].position.settling_time);
    EXPECT_EQ(a[i].attitude.settling_time, b[i].attitude.settling_time);
    EXPECT_EQ(a[i].score, b[i].score);  // bit-identical
  }
  // A different seed changes the samples.
  o.seed = 6;
  const std::vector<SampleOutcome> c = RunSettlingStudy(VerifyProblem::Make(Regulation(2.0), o));
  EXPECT_NE(c[0].offsets, a[0].offsets);
}

// Any sample replays alone: its offsets, simulated by themselves, give the same outcome; and the
// replay scenario puts the same initial state into a plain scenario.
TEST(MonteCarlo, SampleReplaysAlone) {
  VerifyOptions o = SmallOptions(12);
  const VerifyProblem p = VerifyProblem::Make(Regulation(2.0), o);
  const std::vector<SampleOutcome> all = RunSettlingStudy(p);
  const SampleOutcome& target = all[7];
  const OffsetVector again = SampleOffsets(o.sampling, 5, 7);
  EXPECT_EQ(again, target.offsets);
  const SampleOutcome alone = EvaluateOffsets(p, {again}, {7}, 1)[0];
  EXPECT_EQ(alone.score, target.score);
  EXPECT_EQ(alone.status, target.status);
  const Scenario replay = ReplayScenario(p, target.offsets);
  const BatchProblem pb = ProblemFromScenario(replay, false);
  BatchProblem with_tol = pb;
  with_tol.settling.position = o.settling.position;
  with_tol.settling.attitude = o.settling.attitude;
  const InstanceResult r = SimulateBatch(with_tol).instances[0];
  EXPECT_EQ(Classify(p, r, target.offsets, 7).score, target.score);
  // The --set form round-trips the initial state through text.
  const Scenario from_text = ParseScenario("trajectory: {type: setpoint}\nsimulation: {t_end: 2}\n", "r.yaml",
                                           ReplayOverrides(p, target.offsets));
  EXPECT_EQ(from_text.initial.position, replay.initial.position);
  EXPECT_EQ(from_text.initial.body_rates, replay.initial.body_rates);
}

TEST(MonteCarlo, SummaryCountsAndBounds) {
  const VerifyProblem p = VerifyProblem::Make(Regulation(2.0), SmallOptions(1));
  std::vector<SampleOutcome> outs;
  auto add = [&](SampleStatus st, Verdict v, double score) {
    SampleOutcome o;
    o.index = static_cast<long long>(outs.size());
    o.status = st;
    o.verdicts.fill(v);
    o.score = score;
    o.position.settled = o.attitude.settled = st == SampleStatus::kSettled;
    o.position.settling_time = score;
    o.attitude.settling_time = score / 2;
    outs.push_back(o);
  };
  add(SampleStatus::kSettled, Verdict::kHolds, 1.0);
  add(SampleStatus::kSettled, Verdict::kHolds, 2.0);
  add(SampleStatus::kNotSettled, Verdict::kInconclusive, 3.0);
  add(SampleStatus::kDiverged, Verdict::kViolation, 6.0);
  outs[3].cause = DivergenceCause::kAttitudeLimit;
  const VerifySummary s = Summarize(p, VectorRecords<SampleOutcome>(outs));
  EXPECT_EQ(s.samples, 4);
  EXPECT_EQ(s.settled, 2);
  EXPECT_EQ(s.not_settled, 1);
  EXPECT_EQ(s.diverged, 1);
  EXPECT_EQ(s.selected().violations, 1);
  EXPECT_EQ(s.selected().inconclusive, 1);
  EXPECT_EQ(s.settling.count, 2);
  EXPECT_EQ(s.settling.max, 2.0);
  EXPECT_EQ(s.worst, 3);
  EXPECT_EQ(s.divergence_causes.at("attitude_limit"), 1);
  EXPECT_DOUBLE_EQ(s.selected().violation_upper_bound, ClopperPearsonUpper(1, 3, 0.95));
  EXPECT_DOUBLE_EQ(s.selected().violation_upper_bound_conservative, ClopperPearsonUpper(2, 4, 0.95));
}

// Per bound: counts, Clopper–Pearson bounds and from which initial error on the bound is violated.
TEST(MonteCarlo, SummaryPerBound) {
  VerifyOptions opt = SmallOptions(1);
  opt.bound = BoundKind::kTight;
  const VerifyProblem p = VerifyProblem::Make(Regulation(2.0), opt);
  std::vector<SampleOutcome> outs;
  // (initial error, verdict printed, corrected, tight)
  const std::tuple<double, Verdict, Verdict, Verdict> rows[] = {
      {0.1, Verdict::kHolds, Verdict::kHolds, Verdict::kHolds},
      {0.9, Verdict::kHolds, Verdict::kHolds, Verdict::kViolation},
      {0.4, Verdict::kHolds, Verdict::kHolds, Verdict::kViolation},
      {2.0, Verdict::kViolation, Verdict::kInconclusive, Verdict::kViolation},
      {0.3, Verdict::kHolds, Verdict::kHolds, Verdict::kHolds}};
  for (const auto& [e, vp, vc, vt] : rows) {
    SampleOutcome o;
    o.index = static_cast<long long>(outs.size());
    o.initial_position_error = e;
    o.verdicts = {vp, vc, vt};
    o.position.verdicts = o.verdicts;
    outs.push_back(o);
  }
  const VerifySummary s = Summarize(p, VectorRecords<SampleOutcome>(outs));
  const BoundSummary& printed = s.by_bound[static_cast<size_t>(BoundKind::kPrinted)];
  const BoundSummary& corrected = s.by_bound[static_cast<size_t>(BoundKind::kCorrected)];
  const BoundSummary& tight = s.by_bound[static_cast<size_t>(BoundKind::kTight)];
  EXPECT_EQ(printed.violations, 1);
  EXPECT_EQ(printed.position_violations, 1);
  EXPECT_EQ(*printed.first_violation_initial_error, 2.0);
  EXPECT_EQ(printed.samples_from_first_violation, 1);
  EXPECT_FALSE(corrected.first_violation_initial_error.has_value());
  EXPECT_EQ(corrected.inconclusive, 1);
  EXPECT_DOUBLE_EQ(corrected.violation_upper_bound, ClopperPearsonUpper(0, 4, 0.95));
  EXPECT_EQ(tight.violations, 3);
  EXPECT_EQ(*tight.first_violation_initial_error, 0.4);
  EXPECT_EQ(tight.first_violation, 2);
  EXPECT_EQ(tight.samples_from_first_violation, 3);  // 0.4, 0.9, 2.0
  EXPECT_DOUBLE_EQ(tight.violation_upper_bound, ClopperPearsonUpper(3, 5, 0.95));
  EXPECT_EQ(tight.position_s, p.bounds.position.T_star);
  // The summary line follows options.bound.
  EXPECT_EQ(s.bound, BoundKind::kTight);
  EXPECT_EQ(&s.selected(), &tight);
  const nlohmann::json j = ReportToJson(p, VectorRecords<SampleOutcome>(outs), s, nullptr, nullptr);
  EXPECT_EQ(j["bound"], "tight");
  EXPECT_EQ(j["by_bound"]["tight"]["first_violation_initial_error"], 0.4);
  EXPECT_EQ(j["by_bound"]["tight"]["first_violation_sample"], 2);
  EXPECT_TRUE(j["by_bound"]["corrected"]["first_violation_initial_error"].is_null());
  EXPECT_EQ(j["violations"], 3);
}

TEST(VerifyProblem, RejectsSamplesBeyondTheDivergenceAngle) {
  VerifyOptions o = SmallOptions(1);
  o.sampling.attitude = {1.6, 0.1, 0.1};  // 1.6 rad = 91.7 deg > 89 deg
  try {
    VerifyProblem::Make(Regulation(2.0), o);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "sampling.attitude");
  }
}

}  // namespace
}  // namespace ftq::verify

namespace ftq::verify {
namespace {

// With random disturbances in the scenario every sample has its own realisation (its stream is its
// index) and replays it: identical offsets, different streams, different runs.
TEST(MonteCarlo, EachSampleHasItsOwnDisturbanceStream) {
  Scenario s = Regulation(2.0);
  s.disturbances.gust_sigma = {0.5, 0.5, 0.5};
  VerifyOptions o = SmallOptions(3);
  o.sampling.position = o.sampling.velocity = o.sampling.attitude = o.sampling.body_rates = {0, 0, 0};
  const VerifyProblem p = VerifyProblem::Make(s, o);
  const std::vector<SampleOutcome> mc = RunSettlingStudy(p);
  EXPECT_EQ(mc[0].offsets, mc[1].offsets);  // the same initial state...
  EXPECT_NE(mc[0].score, mc[1].score);      // ...flown through different gusts
  EXPECT_EQ(mc[1].stream, 1u);
  EXPECT_EQ(EvaluateOffsets(p, {mc[1].offsets}, {1}, 1)[0].score, mc[1].score);
}

}  // namespace
}  // namespace ftq::verify

namespace ftq::verify {
namespace {

TEST(Classify, ControllersWithoutABoundGetSettlingStatisticsAndNoVerdict) {
  for (const char* setting : {"controller.type=pid", "controller.type=se3", "gains.mu=1"}) {
    std::vector<std::string> sets = {setting, "trajectory.type=setpoint", "simulation.t_end=3"};
    if (std::string(setting) == "gains.mu=1") sets.push_back("gains.nu=1");
    const Scenario s = ParseScenario("", "t.yaml", sets);
    const VerifyProblem p = VerifyProblem::Make(s, SmallOptions(12));
    EXPECT_FALSE(p.has_bound()) << setting;
    EXPECT_NE(p.no_bound.find("no fixed-time bound"), std::string::npos) << p.no_bound;
    const std::vector<SampleOutcome> out = RunSettlingStudy(p);
    const VerifySummary sum = Summarize(p, VectorRecords<SampleOutcome>(out));
    long long settled = 0;
    for (const SampleOutcome& o : out) {
      EXPECT_EQ(p.verdict(o.verdicts), Verdict::kNoBound) << setting;
      settled += o.status == SampleStatus::kSettled;
    }
    EXPECT_EQ(sum.selected().holds + sum.selected().violations + sum.selected().inconclusive, 0) << setting;
    EXPECT_EQ(sum.settled, settled);
    EXPECT_GT(sum.position.settled, 0) << setting << ": settling is measured for every type";
    const nlohmann::json j = ReportToJson(p, VectorRecords<SampleOutcome>(out), sum, nullptr, nullptr);
    EXPECT_TRUE(j["T_max"].is_null());
    EXPECT_TRUE(j["bounds"].is_null());
    EXPECT_TRUE(j["violation_upper_bound"].is_null());
    EXPECT_EQ(j["no_bound"], p.no_bound);
    EXPECT_TRUE(j["position"]["T_max"].is_null());
  }
}

}  // namespace
}  // namespace ftq::verify
