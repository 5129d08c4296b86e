// The cost of a candidate: weighted metrics, the divergence penalty, the T_max barrier, batching
// of many candidates into one simulation, and the refinement residuals.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/tuning/cost.h"
#include "ftq/tuning/parameter_space.h"
#include "test_util.h"

namespace ftq::tuning {
namespace {

using testing::Parse;

constexpr const char* kTwoInstances = R"(
parameters: {rho21: {lower: 0.001, upper: 30}}
cost: {weights: {ise_position: 1, control_effort_torque: 0.1}, divergence_penalty: 1000}
scenario_set: {initial: {count: 2, position: 0.2}}
)";

CandidateEvaluator MakeEvaluator(const TuningSpec& spec, const Scenario& base) {
  return CandidateEvaluator(BuildScenarioSet(base, spec.scenario_set), spec.cost, spec.constraint);
}

TEST(Cost, DivergencePenaltyIsFiniteAndLargerTheEarlier) {
  const double p = 1000;
  double previous = INFINITY;
  for (double t = 0.0; t <= 2.0; t += 0.125) {
    const double c = DivergenceCost(p, t, 0.0, 2.0);
    EXPECT_TRUE(std::isfinite(c));
    EXPECT_GE(c, p);
    EXPECT_LE(c, 2 * p);
    EXPECT_LT(c, previous) << "t_div = " << t;
    previous = c;
  }
  // The barrier lies above every divergence cost and grows with the violation.
  EXPECT_GE(InfeasibleCost(p, 100.0, 100.0), 2 * p);
  EXPECT_LT(InfeasibleCost(p, 150.0, 100.0), InfeasibleCost(p, 1e6, 100.0));
  EXPECT_TRUE(std::isfinite(InfeasibleCost(p, 1e300, 1.0)));
}

TEST(Cost, IsTheWeightedMeanOfTheMetricsOfOneBatchedCall) {
  const TuningSpec spec = Parse(kTwoInstances);
  const Scenario base = testing::ShortScenario();
  CandidateEvaluator ev = MakeEvaluator(spec, base);
  Gains g = base.gains;
  g.rho21 = {5, 5, 5};
  const CandidateResult r = ev.Evaluate(g);
  ASSERT_EQ(r.status, CandidateStatus::kOk);
  EXPECT_EQ(ev.batch_calls(), 1);

  // The same instances simulated here directly.
  BatchProblem pb;
  pb.simulation = base.simulation;
  pb.trajectories = ev.set().trajectories;
  for (Instance in : ev.set().instances) {
    in.gains = g;
    pb.instances.push_back(in);
  }
  const BatchResult direct = SimulateBatch(pb);
  double expected = 0;
  for (const InstanceResult& ir : direct.instances) {
    expected += (ir.metrics.ise_position + 0.1 * ir.metrics.control_effort_torque) / 2;
  }
  EXPECT_EQ(r.cost, expected);
  EXPECT_EQ(r.mean_metrics[MetricIndex("ise_position")],
            (direct.instances[0].metrics.ise_position + direct.instances[1].metrics.ise_position) / 2);
  EXPECT_EQ(ev.instance_steps(), 2 * base.simulation.steps());
}

TEST(Cost, ManyCandidatesInOneCallEqualOneByOne) {
  const TuningSpec spec = Parse(kTwoInstances);
  const Scenario base = testing::ShortScenario();
  const ParameterSpace space(spec, base.gains);
  std::vector<CandidateGains> candidates;
  for (double u : {0.1, 0.5, 0.8, 0.95, 1.0}) candidates.push_back(space.ToGains(space.ToValues(&u)));
  CandidateEvaluator together = MakeEvaluator(spec, base);
  const std::vector<CandidateResult> all = together.Evaluate(candidates);
  EXPECT_EQ(together.batch_calls(), 1);
  CandidateEvaluator alone = MakeEvaluator(spec, base);
  for (size_t c = 0; c < candidates.size(); ++c) {
    const CandidateResult one = alone.Evaluate(candidates[c]);
    EXPECT_EQ(all[c].cost, one.cost) << c;  // lanes never interact: bit-identical
    EXPECT_EQ(all[c].status, one.status) << c;
  }
}

TEST(Cost, ADivergingCandidateCostsAFinitePenalty) {
  const TuningSpec spec = Parse(kTwoInstances);
  const Scenario base = testing::ShortScenario();
  CandidateEvaluator ev = MakeEvaluator(spec, base);
  Gains g = base.gains;
  g.rho21 = {0.002, 0.002, 0.002};  // the attitude loop cannot hold the vehicle
  const CandidateResult r = ev.Evaluate(g);
  ASSERT_EQ(r.status, CandidateStatus::kDiverged);
  EXPECT_GE(r.diverged, 1);
  EXPECT_GT(r.first_divergence_s, 0.0);
  EXPECT_LT(r.first_divergence_s, base.simulation.t_end);
  EXPECT_TRUE(std::isfinite(r.cost));
  EXPECT_GE(r.cost, 1000.0 * r.diverged / 2);  // each diverged instance costs more than P
  for (double m : r.mean_metrics) EXPECT_TRUE(std::isfinite(m));
  // A diverged instance settled nowhere: the mean settling times have no value (SPEC §6), not
  // t_end + dt or any other number.
  EXPECT_FALSE(r.Mean(MetricIndex("settling_time_position")).has_value());
  EXPECT_FALSE(r.Mean(MetricIndex("settling_time_attitude")).has_value());
  EXPECT_TRUE(r.Mean(MetricIndex("max_position_error")).has_value());
}

TEST(Cost, BarrierSkipsInfeasibleCandidatesAndNloptMethodSimulatesThem) {
  TuningSpec spec = Parse(std::string(kTwoInstances) + "constraint: {t_max: 1000}\n");
  const Scenario base = testing::ShortScenario();
  CandidateEvaluator barrier = MakeEvaluator(spec, base);
  const Gains table1 = base.gains;  // T_max ≈ 4.4e3 s: infeasible
  const CandidateResult r = barrier.Evaluate(table1);
  EXPECT_EQ(r.status, CandidateStatus::kInfeasible);
  EXPECT_EQ(barrier.instance_steps(), 0);
  EXPECT_GT(r.t_max_s, 1000.0);
  EXPECT_EQ(r.cost, InfeasibleCost(1000.0, r.t_max_s, 1000.0));
  EXPECT_NEAR(r.t_max_s, SubsystemTmax(ComputeFixedTimeBounds(table1), TmaxSubsystem::kMax), 1e-9);

  spec.constraint.method = ConstraintMethod::kNlopt;
  CandidateEvaluator nlopt = MakeEvaluator(spec, base);
  const CandidateResult s = nlopt.Evaluate(table1);
  EXPECT_EQ(s.status, CandidateStatus::kInfeasible);
  EXPECT_GT(nlopt.instance_steps(), 0);
  EXPECT_LT(s.cost, 1000.0);  // the plain cost: NLopt handles the constraint itself
  EXPECT_FALSE(s.feasible());
}

// constraint.bound names the bound of SPEC §5a: Table 1's T* = 603 s meets a 1000 s bound that its
// printed and corrected T_max (≈ 4389 s) do not.
TEST(Cost, ConstraintBoundNamesTheBound) {
  const Scenario base = testing::ShortScenario();
  const Gains table1 = base.gains;
  const FixedTimeBounds b = ComputeFixedTimeBounds(table1);
  for (const auto& [name, kind] : {std::pair{"printed", BoundKind::kPrinted},
                                   std::pair{"corrected", BoundKind::kCorrected},
                                   std::pair{"tight", BoundKind::kTight}}) {
    TuningSpec spec = Parse(std::string(kTwoInstances) + "constraint: {t_max: 1000, bound: " + name + "}\n");
    EXPECT_EQ(spec.constraint.bound, kind);
    CandidateEvaluator ev = MakeEvaluator(spec, base);
    const CandidateResult r = ev.Evaluate(table1);
    EXPECT_EQ(r.t_max_s, SubsystemTmax(b, TmaxSubsystem::kMax, kind)) << name;
    EXPECT_EQ(r.status == CandidateStatus::kInfeasible, kind != BoundKind::kTight) << name;
  }
  EXPECT_NEAR(SubsystemTmax(b, TmaxSubsystem::kMax, BoundKind::kTight), 603.024181874166, 1e-9);
  EXPECT_NEAR(SubsystemTmax(b, TmaxSubsystem::kAttitude, BoundKind::kCorrected), 4389.14606857226, 1e-8);
}

TEST(Cost, InvalidGainsAreAnErrorStatusNotAThrow) {
  const TuningSpec spec = Parse(kTwoInstances);
  const Scenario base = testing::ShortScenario();
  CandidateEvaluator ev = MakeEvaluator(spec, base);
  Gains g = base.gains;
  g.mu = 0.5;
  CandidateResult r;
  EXPECT_NO_THROW(r = ev.Evaluate(g));
  EXPECT_EQ(r.status, CandidateStatus::kError);
  EXPECT_TRUE(std::isfinite(r.cost));
  EXPECT_NE(r.message.find("mu"), std::string::npos) << r.message;
}

TEST(Cost, ResidualsSumToTheWeightedIse) {
  const TuningSpec spec = Parse(kTwoInstances);
  const Scenario base = testing::ShortScenario();
  CandidateEvaluator ev = MakeEvaluator(spec, base);
  RefineSpec req;
  req.sample_interval_s = 0.01;
  req.position_weight = 1.0;
  req.attitude_weight = 2.0;
  Gains g = base.gains;
  g.rho21 = {5, 5, 5};
  const CandidateResult r = ev.Evaluate({g}, &req).front();
  ASSERT_EQ(static_cast<int>(r.residuals.size()), ev.ResidualCount(req));
  EXPECT_EQ(ev.ResidualCount(req), 6 * 201 * 2);
  double sum_sq = 0;
  for (double x : r.residuals) sum_sq += x * x;
  const double ise = r.mean_metrics[MetricIndex("ise_position")] +
                     2.0 * r.mean_metrics[MetricIndex("ise_attitude")];
  // A 10 ms rectangle rule against the 1 ms one of the metrics, on errors that change by at most a
  // few percent per 10 ms: agreement to 5 %.
  constexpr double kSamplingTol = 0.05;
  EXPECT_NEAR(sum_sq, ise, kSamplingTol * ise);
}

}  // namespace
}  // namespace ftq::tuning
