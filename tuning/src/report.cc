#include "ftq/tuning/report.h"

#include <algorithm>

#include "ftq/fixed_time_bound.h"
#include "ftq/format.h"
#include "ftq/result_record.h"
#include "ftq/scenario_io.h"
#include "ftq/tuning/cost.h"

namespace ftq::tuning {

/// report.json's `stages`: one object per stage, keyed by the member names.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(StageSummary, algorithm, result, objective_calls, simulated, best_cost)

namespace {

/// The three bounds at the constraint's η (the η of history.csv's t_max_s).
nlohmann::json BoundsJson(const Scenario& base, const Gains& g, double eta) {
  const std::string no_bound = NoBoundReason(base.controller.type, g);
  if (!no_bound.empty()) return {{"none", no_bound}};
  try {
    const FixedTimeBounds b = ComputeFixedTimeBounds(g, eta);
    const auto one = [&](BoundKind k) {
      return nlohmann::json{{"attitude_s", b.attitude.Time(k)}, {"position_s", b.position.Time(k)},
                            {"max_s", std::max(b.attitude.Time(k), b.position.Time(k))}};
    };
    // the printed T_max at the top level (as before), the other two bounds of SPEC §5a beside it
    nlohmann::json j = one(BoundKind::kPrinted);
    j["corrected"] = one(BoundKind::kCorrected);
    j["tight"] = one(BoundKind::kTight);
    return j;
  } catch (const std::exception& e) {
    return {{"error", e.what()}};
  }
}

/// The mean metrics of a candidate; null where a mean has no value (SPEC §6: a settling time that
/// some instance did not reach).
nlohmann::json MetricsJson(const CandidateResult& c) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < kMetricCount; ++k) j[MetricTable()[k].name] = OrNull(c.Mean(k));
  return j;
}

nlohmann::json EntryJson(const JournalEntry& e) {
  return {{"evaluation", e.evaluation},
          {"stage", e.stage},
          {"cost", e.result.cost},
          {"status", kCandidateStatusNames[static_cast<int>(e.result.status)]},
          {"diverged_instances", e.result.diverged},
          {"first_divergence_s", e.result.diverged ? nlohmann::json(e.result.first_divergence_s)
                                                   : nlohmann::json(nullptr)}};
}

/// "A -> B -> ceres": the search stages in order, then the refinement when enabled.
std::string AlgorithmChain(const TuningSpec& spec) {
  std::string algorithm;
  for (const auto& s : spec.algorithm.stages) algorithm += (algorithm.empty() ? "" : " -> ") + s.algorithm;
  if (spec.refine.enabled) algorithm += " -> ceres";
  return algorithm;
}

/// Every free parameter: its initial and best value, box and scale.
nlohmann::json FreeParametersJson(const TuningSpec& spec, const TuneResult& r) {
  nlohmann::json params = nlohmann::json::object();
  for (size_t i = 0; i < r.parameter_names.size(); ++i) {
    const auto& p = spec.parameters[i];
    params[p.name] = {{"initial", r.initial.values[i]},
                      {"best", r.best.values[i]},
                      {"lower", p.lower},
                      {"upper", p.upper},
                      {"scale", kScaleNames[static_cast<int>(p.scale)]}};
  }
  return params;
}

/// Every weighted metric of the cost: its weight and mean before and after.
nlohmann::json CostMetricsJson(const TuningSpec& spec, const TuneResult& r) {
  nlohmann::json cost_metrics = nlohmann::json::object();
  for (const auto& [name, w] : spec.cost.weights) {
    const int k = MetricIndex(name);
    cost_metrics[name] = {{"weight", w},
                          {"before", OrNull(r.initial.result.Mean(k))},
                          {"after", OrNull(r.best.result.Mean(k))}};
  }
  return cost_metrics;
}

/// The gain block of the tuned controller type (gains for ftbnn, pid or se3) with `c` applied.
nlohmann::json GainBlockJson(const Scenario& base, const CandidateGains& c) {
  Scenario s = base;
  c.ApplyTo(s);
  return ScenarioToJson(s)[GainBlockKey(base.controller.type)];
}

nlohmann::json RefineJson(const TuneResult& r) {
  if (!r.refine.ran) return nullptr;
  return {{"termination", r.refine.termination},
          {"iterations", r.refine.iterations},
          {"least_squares_cost_before", r.refine.ls_cost_before},
          {"least_squares_cost_after", r.refine.ls_cost_after},
          {"cost_before", r.refine_cost_before},
          {"cost_after", r.refine_cost_after},
          {"batched_calls", r.refine.oracle_calls},
          {"jacobians", r.refine.jacobians}};
}

}  // namespace

nlohmann::json TuneReportWithInstances(const Scenario& base, const TuningSpec& spec, const TuneResult& r,
                                       const std::string& scenario_file, const std::string& best_yaml,
                                       const std::vector<std::string>& tuning_overrides, int threads) {
  using nlohmann::json;
  const ScenarioSet set = BuildScenarioSet(base, spec.scenario_set);
  const BatchResult flown = FlyScenarioSet(set, r.best_gains, {}, threads);
  const std::string prefix = TuneReplayPrefix(best_yaml, spec.file, tuning_overrides);
  json best_instances = json::array();
  for (int k = 0; k < static_cast<int>(set.instances.size()); ++k) {
    best_instances.push_back(InstanceRecordJson(set, k, flown.instances[k], prefix, spec.scenario_set.seed));
  }
  return {
      {"format", "ftquad-tune-report/2"},
      {"algorithm", AlgorithmChain(spec)},
      {"stages", r.stages},
      {"evaluations", r.evaluations},
      {"objective_calls", r.objective_calls},
      {"simulated_this_run", r.simulated},
      {"journal_hits_this_run", r.journal_hits},
      {"resimulated_for_residuals_this_run", r.resimulated_for_residuals},
      {"speculative_unused_this_run", r.speculative_unused},
      {"simulate_batch_calls_this_run", r.batch_calls},
      {"initial_cost", r.initial.result.cost},
      {"best_cost", r.best.result.cost},
      {"relative_improvement",
       r.initial.result.cost > 0 ? 1.0 - r.best.result.cost / r.initial.result.cost : 0.0},
      {"initial", EntryJson(r.initial)},
      {"best", EntryJson(r.best)},
      {"best_feasible", r.best_feasible},
      {"free_parameters", FreeParametersJson(spec, r)},
      {"controller_type", kControllerTypeNames[static_cast<int>(base.controller.type)]},
      {"best_gains", GainBlockJson(base, r.best_gains)},
      {"initial_gains", GainBlockJson(base, r.initial_gains)},
      {"t_max",
       {{"initial", BoundsJson(base, r.initial_gains.gains, spec.constraint.eta)},
        {"best", BoundsJson(base, r.best_gains.gains, spec.constraint.eta)}}},
      {"t_max_bound_s", OrNull(spec.constraint.bound_s)},
      {"cost_metrics", CostMetricsJson(spec, r)},
      {"metrics_before", MetricsJson(r.initial.result)},
      {"metrics_after", MetricsJson(r.best.result)},
      {"instances", r.instances},
      {"steps_per_instance", base.simulation.steps()},
      {"instance_steps", r.instance_steps},
      {"stop_reason", r.stop_reason},
      {"interrupted", r.interrupted},
      {"scenario_file", scenario_file.empty() ? json(nullptr) : json(scenario_file)},
      {"tuning_file", spec.file},
      {"refine", RefineJson(r)},
      {"tuning", TuningToJson(spec)},
      {"best_instances", best_instances},
  };
}

nlohmann::json TuneRunJson(const TuneResult& r) {
  return {{"simulation_s", r.simulation_s},
          {"instance_steps_per_s", r.simulation_s > 0 ? r.instance_steps / r.simulation_s : 0.0},
          {"evaluations_per_s", r.run_s > 0 ? r.simulated / r.run_s : 0.0},
          {"run_s", r.run_s},
          {"elapsed_s", r.elapsed_s}};
}

Scenario TunedScenario(const Scenario& base, const TuneResult& r) {
  Scenario tuned = base;
  r.best_gains.ApplyTo(tuned);
  tuned.name = base.name + "-tuned";
  return tuned;
}

std::string BestYaml(const Scenario& base, const TuneResult& r, const std::string& tuning_file) {
  return "# " + std::string(r.interrupted ? "best so far (interrupted)" : "tuned") +
         " by ftquad tune --tuning " + tuning_file + ": cost " + FormatRoundTrip(r.best.result.cost) +
         " (start " + FormatRoundTrip(r.initial.result.cost) + ")\n" + ScenarioToYaml(TunedScenario(base, r));
}

BatchResult FlyScenarioSet(const ScenarioSet& set, const CandidateGains& gains,
                           const std::vector<int>& record, int threads) {
  BatchProblem pb;
  pb.simulation = set.simulation;
  pb.trajectories = set.trajectories;
  pb.instances = set.instances;
  for (Instance& in : pb.instances) gains.ApplyTo(in);
  pb.record = record;
  BatchOptions options;
  options.threads = threads;
  return SimulateBatch(pb, options);
}

std::string TuneReplayPrefix(const std::string& scenario_file, const std::string& tuning_file,
                             const std::vector<std::string>& tuning_overrides) {
  std::string command = "ftquad tune";
  if (!scenario_file.empty()) command += " --scenario " + ShellWord(scenario_file);
  command += " --tuning " + ShellWord(tuning_file);
  for (const std::string& o : tuning_overrides) command += " --tuning-set " + ShellWord(o);
  return command;
}

nlohmann::json InstanceRecordJson(const ScenarioSet& set, int k, const InstanceResult& r,
                                  const std::string& replay_prefix, std::uint64_t seed) {
  nlohmann::json j{{"instance", k}, {"label", set.labels[k]}};
  const ReplayRecord replay{replay_prefix + " --replay " + std::to_string(k) + " --out DIR", seed, k};
  j.update(ResultRecordJson(r, set.simulation, replay));
  return j;
}

}  // namespace ftq::tuning
