// ftquad tune --scenario FILE --tuning FILE --out DIR [--resume] [--set key=value ...]
//             [--tuning-set key=value ...] [--threads N] [--replay K]
//
// Tunes the gains of a scenario with the tuning file (docs/tuning-reference.md) and writes
// DIR/history.csv (the journal, written as it goes), DIR/best.yaml (a complete scenario with the
// tuned gains), DIR/report.json (with one result record per instance flown with the best gains)
// and DIR/convergence.png. With --replay K it tunes nothing: it flies instance K of the scenario
// set with the scenario's gains and writes DIR/summary.json and DIR/trajectory.csv.
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "commands.h"
#include "ftq/fixed_time_bound.h"
#include "ftq/scenario_io.h"
#include "ftq/result_record.h"
#include "ftq/tuning/report.h"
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
  std::optional<long long> replay;
};


/// --replay K: instance K of the scenario set alone, with the scenario's gains.
int RunReplay(const TuneArgs& a, const Scenario& base, const tuning::TuningSpec& spec) {
  const tuning::ScenarioSet set = tuning::BuildScenarioSet(base, spec.scenario_set);
  const long long n = static_cast<long long>(set.instances.size());
  if (*a.replay < 0 || *a.replay >= n) {
    std::cerr << "ftquad tune: --replay: "
              << Violation("replay", std::to_string(*a.replay),
                           "0 <= replay < " + std::to_string(n) + " (the instances of the scenario set)")
              << '\n';
    return kExitBadInput;
  }
  const int k = static_cast<int>(*a.replay);
  try {
    // the set's other instances are not flown: one instance alone, recorded
    tuning::ScenarioSet one = set;
    one.instances = {set.instances[k]};
    const BatchResult res = tuning::FlyScenarioSet(one, tuning::CandidateGains::Of(base), {0}, a.threads);
    const InstanceResult& r = res.instances[0];
    nlohmann::json summary = tuning::InstanceRecordJson(
        set, k, r, tuning::TuneReplayPrefix(a.scenario, a.tuning, a.tuning_overrides), spec.scenario_set.seed);
    summary["format"] = "ftquad-tune-instance/1";
    summary["scenario_set_instances"] = n;
    WriteInstanceOutputs(a.out, a.force, {a.scenario, a.tuning}, summary, r, res.recordings[0], set.simulation,
                         "instance " + std::to_string(k) + " (" + set.labels[k] + ")");
  } catch (const ConfigError& e) {
    std::cerr << "ftquad tune: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "ftquad tune: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

int RunTune(const TuneArgs& a) {
  Scenario base;
  tuning::TuningSpec spec;
  try {
    base = LoadScenario(a.scenario, a.overrides);
    spec = tuning::LoadTuning(a.tuning, a.tuning_overrides);
    tuning::CheckTuningAgainstScenario(base, spec);
    if (a.replay) return RunReplay(a, base, spec);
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
    options.interrupt = &Interrupted();
    options.on_progress = [&progress](const tuning::TuneProgress& p) {
      if (!progress) progress = std::make_unique<Progress>("tune", p.budget);
      char extra[160];
      std::snprintf(extra, sizeof(extra), "best %.6g  %lld evaluated  [%s]", p.best_cost,
                    p.evaluations, p.stage.c_str());
      progress->Update(p.objective_calls, extra);
    };
    {
      const SigintGuard sigint;
      result = tuning::Tune(base, spec, options);
    }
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
    dir->Write("best.yaml", tuning::BestYaml(base, result, a.tuning));
    dir->WriteJson("report.json", tuning::TuneReportWithInstances(base, spec, result, a.scenario,
                                                                  (*dir / "best.yaml").string(),
                                                                  a.tuning_overrides, a.threads));
    dir->WriteJson("run.json", tuning::TuneRunJson(result));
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
  cmd->add_option("--replay", args->replay,
                  "Tune nothing: fly instance K of the scenario set alone with the scenario's gains "
                  "(the replay of report.json's best_instances, with --scenario DIR/best.yaml)");
  AddForceFlag(cmd, args->force);
  cmd->callback([args, &run] { run = [args] { return RunTune(*args); }; });
}

FTQ_REGISTER_COMMAND(AddTuneCommand);

}  // namespace ftq::cli
