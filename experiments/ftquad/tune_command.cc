// ftquad tune --scenario FILE --tuning FILE --out DIR [--resume] [--set key=value ...]
//             [--tuning-set key=value ...] [--threads N]
//
// Tunes the gains of a scenario with the tuning file (docs/tuning-reference.md) and writes
// DIR/history.csv (the journal, written as it goes), DIR/best.yaml (a complete scenario with the
// tuned gains), DIR/report.json and DIR/convergence.png.
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "commands.h"
#include "ftq/fixed_time_bound.h"
#include "ftq/scenario_io.h"
#include "ftq/tuning/cost.h"
#include "ftq/tuning/tuner.h"
#include "ftq/tuning/tuning_spec.h"
#include "ftq/yaml_fields.h"
#include "output.h"

namespace ftq::cli {
namespace {

struct TuneArgs {
  std::string scenario;
  std::string tuning;
  std::string out;
  bool resume = false;
  int threads = 0;
  bool force = false;
  std::vector<std::string> overrides;
  std::vector<std::string> tuning_overrides;
};

std::atomic<bool> g_interrupt{false};
extern "C" void OnInterrupt(int) { g_interrupt.store(true); }

nlohmann::json BoundsJson(const Scenario& base, const Gains& g) {
  const std::string no_bound = NoBoundReason(base.controller.type, g);
  if (!no_bound.empty()) return {{"none", no_bound}};
  try {
    const FixedTimeBounds b = ComputeFixedTimeBounds(g);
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
nlohmann::json MetricOrNull(const tuning::CandidateResult& c, int k) {
  const auto v = c.Mean(k);
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json MetricsJson(const tuning::CandidateResult& c) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < tuning::kMetricCount; ++k) j[tuning::MetricTable()[k].name] = MetricOrNull(c, k);
  return j;
}

nlohmann::json EntryJson(const tuning::JournalEntry& e) {
  return {{"evaluation", e.evaluation},
          {"stage", e.stage},
          {"cost", e.result.cost},
          {"status", tuning::kCandidateStatusNames[static_cast<int>(e.result.status)]},
          {"diverged_instances", e.result.diverged},
          {"first_divergence_s", e.result.diverged ? nlohmann::json(e.result.first_divergence_s)
                                                   : nlohmann::json(nullptr)}};
}

nlohmann::json Report(const TuneArgs& a, const Scenario& base, const tuning::TuningSpec& spec,
                      const tuning::TuneResult& r) {
  using nlohmann::json;
  std::string algorithm;
  for (const auto& s : spec.algorithm.stages) {
    algorithm += (algorithm.empty() ? "" : " -> ") + std::string(s.algorithm);
  }
  if (spec.refine.enabled) algorithm += " -> ceres";
  json stages = json::array();
  for (const auto& s : r.stages) {
    stages.push_back({{"algorithm", s.algorithm},
                      {"result", s.result},
                      {"objective_calls", s.objective_calls},
                      {"simulated", s.simulated},
                      {"best_cost", s.best_cost}});
  }
  json params = json::object();
  for (size_t i = 0; i < r.parameter_names.size(); ++i) {
    const auto& p = spec.parameters[i];
    params[p.name] = {{"initial", r.initial.values[i]},
                      {"best", r.best.values[i]},
                      {"lower", p.lower},
                      {"upper", p.upper},
                      {"scale", tuning::kScaleNames[static_cast<int>(p.scale)]}};
  }
  json cost_metrics = json::object();
  for (const auto& [name, w] : spec.cost.weights) {
    const int k = tuning::MetricIndex(name);
    cost_metrics[name] = {{"weight", w},
                          {"before", MetricOrNull(r.initial.result, k)},
                          {"after", MetricOrNull(r.best.result, k)}};
  }
  Scenario tuned = base;
  r.best_gains.ApplyTo(tuned);
  Scenario start = base;
  r.initial_gains.ApplyTo(start);
  // the gain block of the tuned controller type: gains (ftbnn), pid or se3
  const char* block = GainBlockKey(base.controller.type);
  const long long steps = base.simulation.steps();
  json report{
      {"format", "ftquad-tune-report/1"},
      {"algorithm", algorithm},
      {"stages", stages},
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
      {"free_parameters", params},
      {"controller_type", kControllerTypeNames[static_cast<int>(base.controller.type)]},
      {"best_gains", ScenarioToJson(tuned)[block]},
      {"initial_gains", ScenarioToJson(start)[block]},
      {"t_max",
       {{"initial", BoundsJson(base, r.initial_gains.gains)}, {"best", BoundsJson(base, r.best_gains.gains)}}},
      {"t_max_bound_s", spec.constraint.bound_s ? json(*spec.constraint.bound_s) : json(nullptr)},
      {"cost_metrics", cost_metrics},
      {"metrics_before", MetricsJson(r.initial.result)},
      {"metrics_after", MetricsJson(r.best.result)},
      {"instances", r.instances},
      {"steps_per_instance", steps},
      {"instance_steps", r.instance_steps},
      {"stop_reason", r.stop_reason},
      {"interrupted", r.interrupted},
      {"scenario_file", a.scenario.empty() ? json(nullptr) : json(a.scenario)},
      {"tuning_file", a.tuning},
      {"tuning", tuning::TuningToJson(spec)},
  };
  if (r.refine.ran) {
    report["refine"] = {{"termination", r.refine.termination},
                        {"iterations", r.refine.iterations},
                        {"least_squares_cost_before", r.refine.ls_cost_before},
                        {"least_squares_cost_after", r.refine.ls_cost_after},
                        {"cost_before", r.refine_cost_before},
                        {"cost_after", r.refine_cost_after},
                        {"batched_calls", r.refine.oracle_calls},
                        {"jacobians", r.refine.jacobians}};
  } else {
    report["refine"] = nullptr;
  }
  return report;
}

/// run.json: the timings of this run (report.json holds none, docs/outputs.md).
nlohmann::json RunJson(const tuning::TuneResult& r) {
  return {{"simulation_s", r.simulation_s},
          {"instance_steps_per_s", r.simulation_s > 0 ? r.instance_steps / r.simulation_s : 0.0},
          {"evaluations_per_s", r.run_s > 0 ? r.simulated / r.run_s : 0.0},
          {"run_s", r.run_s},
          {"elapsed_s", r.elapsed_s}};
}

int RunTune(const TuneArgs& a) {
  Scenario base;
  tuning::TuningSpec spec;
  try {
    base = LoadScenario(a.scenario, a.overrides);
    spec = tuning::LoadTuning(a.tuning, a.tuning_overrides);
    tuning::CheckTuningAgainstScenario(base, spec);
  } catch (const ConfigError& e) {
    std::cerr << "ftquad tune: " << e.what() << '\n';
    return kExitBadInput;
  }
  std::unique_ptr<OutputDir> dir;
  tuning::TuneResult result;
  std::unique_ptr<Progress> progress;
  try {
    // The lock is held for the whole run: a second tune on this --out would corrupt the journal.
    dir = OpenOutputDir(a.out, a.force,
                        {"history.csv", "residuals.bin", "tuning_setup.json", "best.yaml",
                         "report.json", "run.json", "convergence.png"},
                        a.resume, /*can_resume=*/true);
    dir->RecordInput(a.scenario);
    dir->RecordInput(a.tuning);
    tuning::TuneOptions options;
    options.out_dir = dir->path();
    options.resume = a.resume;
    options.threads = a.threads;
    options.interrupt = &g_interrupt;
    options.on_progress = [&progress](const tuning::TuneProgress& p) {
      if (!progress) progress = std::make_unique<Progress>("tune", p.budget);
      char extra[160];
      std::snprintf(extra, sizeof(extra), "best %.6g  %lld evaluated  [%s]", p.best_cost,
                    p.evaluations, p.stage.c_str());
      progress->Update(p.objective_calls, extra);
    };
    g_interrupt.store(false);
    const auto previous = std::signal(SIGINT, OnInterrupt);
    try {
      result = tuning::Tune(base, spec, options);
    } catch (...) {
      std::signal(SIGINT, previous);
      throw;
    }
    std::signal(SIGINT, previous);
    if (progress) progress->Finish();
  } catch (const ConfigError& e) {
    if (progress) progress->Finish();
    std::cerr << "ftquad tune: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    if (progress) progress->Finish();
    std::cerr << "ftquad tune: " << e.what() << '\n';
    return kExitFailure;
  }
  try {
    Scenario tuned = base;
    result.best_gains.ApplyTo(tuned);
    tuned.name = base.name + "-tuned";
    dir->Write("best.yaml",
              "# " + std::string(result.interrupted ? "best so far (interrupted)" : "tuned") +
                  " by ftquad tune --tuning " + a.tuning + ": cost " + FormatDouble(result.best.result.cost) +
                  " (start " + FormatDouble(result.initial.result.cost) + ")\n" + ScenarioToYaml(tuned));
    dir->WriteJson("report.json", Report(a, base, spec, result));
    dir->WriteJson("run.json", RunJson(result));
    for (const char* journal : {"history.csv", "residuals.bin", "tuning_setup.json"}) {
      if (std::filesystem::exists(*dir / journal)) dir->RecordExisting(journal);
    }
    RunPlotScript(*dir, "tuning_convergence.py",
                  {(*dir / "history.csv").string(), "{out}/convergence.png"}, {"convergence.png"});
    if (a.resume) dir->Note("resumed", true);
    if (result.interrupted) dir->Note("interrupted", true);
    dir->Finish();
  } catch (const std::exception& e) {
    std::cerr << "ftquad tune: " << e.what() << '\n';
    return kExitFailure;
  }
  const double rate = result.simulation_s > 0 ? result.instance_steps / result.simulation_s : 0.0;
  std::cout << "cost " << FormatDouble(result.initial.result.cost) << " (start) -> "
            << FormatDouble(result.best.result.cost) << " (best, evaluation " << result.best.evaluation
            << (result.best_feasible ? "" : ", no candidate met the T_max bound") << ")\n"
            << result.evaluations << " evaluations (" << result.simulated << " simulated now, "
            << result.journal_hits << " from the journal), " << result.instances
            << " instances each, " << FormatDouble(result.run_s) << " s, "
            << FormatDouble(rate) << " instance-steps/s\n"
            << "stop: " << result.stop_reason << "\nwrote " << a.out << "/best.yaml, report.json, "
            << "history.csv, convergence.png\n";
  if (result.interrupted) {
    std::cerr << "ftquad tune: interrupted; best so far written; continue with --resume\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void AddTuneCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* cmd = app.add_subcommand("tune", "Tune the controller gains over a scenario set (NLopt, Ceres)");
  cmd->add_option("--scenario", args->scenario, "Scenario file (YAML); default: built-in paper scenario");
  cmd->add_option("--tuning", args->tuning, "Tuning file (YAML), see docs/tuning-reference.md")->required();
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--resume", args->resume, "Continue the run in --out from its history.csv");
  cmd->add_option("--set", args->overrides, "Override a scenario key: key.path=value (repeatable)");
  cmd->add_option("--tuning-set", args->tuning_overrides,
                  "Override a tuning-file key: key.path=value (repeatable)");
  cmd->add_option("--threads", args->threads, "Simulation threads (0 = all cores)")
      ->check(WholeNumberIn(0, kMaxThreads, "threads"));
  AddForceFlag(cmd, args->force);
  cmd->callback([args, &run] { run = [args] { return RunTune(*args); }; });
}

FTQ_REGISTER_COMMAND(AddTuneCommand);

}  // namespace ftq::cli
