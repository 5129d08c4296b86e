#include "ftq/tuning/instances.h"

#include "ftq/format.h"
#include "ftq/result_record.h"
#include "ftq/scenario_io.h"
#include "ftq/tuning/report.h"

namespace ftq::tuning {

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

nlohmann::json BestInstancesJson(const Scenario& base, const TuningSpec& spec, const TuneResult& r,
                                 const std::string& best_yaml,
                                 const std::vector<std::string>& tuning_overrides, int threads) {
  const ScenarioSet set = BuildScenarioSet(base, spec.scenario_set);
  const BatchResult flown = FlyScenarioSet(set, r.best_gains, {}, threads);
  const std::string prefix = TuneReplayPrefix(best_yaml, spec.file, tuning_overrides);
  nlohmann::json records = nlohmann::json::array();
  for (int k = 0; k < static_cast<int>(set.instances.size()); ++k) {
    records.push_back(InstanceRecordJson(set, k, flown.instances[k], prefix, spec.scenario_set.seed));
  }
  return records;
}

nlohmann::json TuneReportWithInstances(const Scenario& base, const TuningSpec& spec, const TuneResult& r,
                                       const std::string& scenario_file, const std::string& best_yaml,
                                       const std::vector<std::string>& tuning_overrides, int threads) {
  nlohmann::json report = TuneReportToJson(base, spec, r, scenario_file, spec.file);
  report["best_instances"] = BestInstancesJson(base, spec, r, best_yaml, tuning_overrides, threads);
  return report;
}

std::string BestYaml(const Scenario& base, const TuneResult& r, const std::string& tuning_file) {
  return "# " + std::string(r.interrupted ? "best so far (interrupted)" : "tuned") +
         " by ftquad tune --tuning " + tuning_file + ": cost " + FormatRoundTrip(r.best.result.cost) +
         " (start " + FormatRoundTrip(r.initial.result.cost) + ")\n" + ScenarioToYaml(TunedScenario(base, r));
}

}  // namespace ftq::tuning
