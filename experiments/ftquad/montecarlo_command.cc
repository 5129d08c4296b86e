// ftquad montecarlo [--scenario FILE] --study FILE [--samples N] [--seed S] --out DIR
//                   [--set key.path=value ...] [--threads T] [--replay I] [--no-plots]
//
// A robustness study (docs/montecarlo-reference.md): N samples of the scenario with the study's
// uncertain parameters and disturbances, their success rate, metric distributions, divergence
// causes, worst samples and sensitivities. Under `mpirun -n K` the samples are sharded across the
// ranks (mpi_shard.h) and rank 0 writes the same bytes a single process writes.
#include <chrono>
#include <ctime>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "commands.h"
#include "ftq/verify/robustness_study.h"
#include "ftq/verify/study.h"
#include "ftq/result_record.h"
#include "ftq/limits.h"
#include "ftq/scenario_io.h"
#include "ftq/yaml_fields.h"
#include "mpi_shard.h"
#include "study_stream.h"
#include "output.h"

namespace ftq::cli {
namespace {

using robustness::Sampler;

struct MontecarloArgs {
  std::string scenario;
  std::string study;
  std::optional<long long> samples;
  std::optional<long long> seed;
  std::string out;
  std::vector<std::string> overrides;
  int threads = 0;
  std::optional<long long> replay;
  bool no_plots = false;
  bool force = false;
  bool resume = false;
};

/// The command line that replays one sample, minus " --replay I --out DIR".
std::string ReplayPrefix(const MontecarloArgs& a, std::uint64_t seed) {
  return robustness::ReplayPrefix(a.scenario, a.study, seed, a.overrides);
}

void WriteSamplesCsv(OutputDir& out, const Sampler& sampler, const robustness::ResultStore& results) {
  std::string header;
  for (const std::string& h : robustness::SamplesCsvHeader(sampler)) {
    header += (header.empty() ? "" : ",") + h;
  }
  CsvWriter csv(out, "samples.csv", header);
  results.ForEach([&](long long i, const InstanceResult& r) {
    csv.Row(robustness::SamplesCsvCells(sampler, i, r));
  });
  csv.Commit();
}

/// The checkpoint's first line: everything that determines the samples (inputs by content), so
/// that --resume continues only the same study.
std::string CheckpointHeader(const MontecarloArgs& a, const Sampler& sampler) {
  Sha256 scenario;
  scenario.Update(ScenarioToJson(sampler.nominal()).dump());
  const nlohmann::json h = {{"format", "ftquad-montecarlo-checkpoint/1"},
                            {"record_bytes", sizeof(InstanceResult)},
                            {"samples", sampler.study().samples},
                            {"replay", ReplayPrefix(a, sampler.study().seed)},
                            {"scenario_sha256", scenario.HexDigest()},
                            {"study_sha256", HashFile(a.study, a.study).sha256}};
  return h.dump();
}

/// --replay I: sample I alone, with its trajectory recorded.
int RunReplay(const MontecarloArgs& a, const Sampler& sampler, long long index) {
  BatchProblem pb = sampler.MakeProblem(index, index + 1);
  pb.record = {0};
  BatchOptions opts;
  opts.threads = a.threads;
  const BatchResult res = SimulateBatch(pb, opts);
  const InstanceResult& r = res.instances[0];
  nlohmann::json summary = robustness::SampleJson(sampler, index, r, ReplayPrefix(a, sampler.study().seed));
  summary["format"] = "ftquad-montecarlo-sample/2";
  summary["study"] = {{"file", sampler.study().file}, {"seed", sampler.study().seed}};
  WriteInstanceOutputs(a.out, a.force, {a.scenario, a.study}, summary, r, res.recordings[0],
                       sampler.nominal().simulation, "sample " + std::to_string(index));
  return kExitOk;
}

void PrintSummary(const nlohmann::json& report, const robustness::Summary& s, double wall_s) {
  const auto& counts = report["counts"];
  const auto& ci = report["success_rate_wilson95"];
  std::printf("samples %lld: %lld succeeded (%.2f %%, 95%% CI %.2f-%.2f %%), %lld diverged\n",
              s.samples, s.succeeded, 100.0 * report["success_rate"].get<double>(),
              100.0 * ci[0].get<double>(), 100.0 * ci[1].get<double>(),
              counts["diverged"].get<long long>());
  for (const auto& [cause, n] : report["divergence_causes"].items()) {
    if (n.get<long long>() > 0) std::printf("  diverged by %s: %lld\n", cause.c_str(), n.get<long long>());
  }
  const auto& mp = report["metrics"]["max_position_error"];
  if (mp.is_null() || mp["p50"].is_null()) {  // statistics of no completed sample are null
    std::printf("max position error [m]: no sample reached t_end\n");
  } else {
    std::printf("max position error [m]: p50 %.4g  p95 %.4g  max %.4g\n", mp["p50"].get<double>(),
                mp["p95"].get<double>(), mp["max"].get<double>());
  }
  for (const char* m : {"failure", "max_position_error", "rms_position_error"}) {
    const auto& top = report["sensitivity"]["top"][m];
    if (top.empty()) continue;
    std::printf("sensitivity of %s:", m);
    for (const auto& t : top) {
      std::printf("  %s %+.3f", t["parameter"].get<std::string>().c_str(), t["rho"].get<double>());
    }
    std::printf("\n");
  }
  std::printf("wall time %.2f s\n", wall_s);
}

int RunMontecarlo(const MontecarloArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  std::unique_ptr<MpiWorld> world;
  try {
    world = std::make_unique<MpiWorld>();
  } catch (const std::exception& e) {
    std::cerr << "ftquad montecarlo: " << e.what() << '\n';
    return kExitFailure;
  }
  // Every rank reads the same inputs, so every rank reaches the same verdict; only rank 0 speaks.
  std::optional<Sampler> sampler;
  try {
    Scenario scenario = LoadScenario(a.scenario, a.overrides);
    // --samples and --seed set the study's keys: the study's rules check them, naming the flag
    robustness::Study study =
        robustness::LoadStudy(a.study, scenario, robustness::StudyFlags(a.samples, a.seed));
    RequireStudySize(static_cast<double>(study.samples), static_cast<double>(scenario.simulation.steps()));
    sampler.emplace(std::move(scenario), std::move(study));
  } catch (const std::invalid_argument& e) {  // ConfigError, FieldError: bad input
    if (world->root()) std::cerr << "ftquad montecarlo: " << e.what() << '\n';
    return kExitBadInput;
  }
  if (a.replay) {
    if (!world->root()) return kExitOk;
    try {
      return RunReplay(a, *sampler, *a.replay);
    } catch (const std::exception& e) {
      std::cerr << "ftquad montecarlo: " << e.what() << '\n';
      return kExitFailure;
    }
  }

  OpenedStudy<InstanceResult> study = OpenStudy<InstanceResult>(
      *world, "montecarlo", a.out, a.force, a.resume,
      {"report.json", "samples.csv", "run.json", "histograms.png", "sensitivity.png"}, {a.scenario, a.study},
      [&] { return CheckpointHeader(a, *sampler); });
  if (study.exit != kExitOk) return study.exit;
  OutputDir* out = study.out.get();
  Checkpoint<InstanceResult>* checkpoint = study.checkpoint.get();
  long long done = study.done;

  const long long n = sampler->study().samples;
  const int threads = a.threads > 0 ? a.threads : world->DefaultThreads();
  const auto sim_start = std::chrono::steady_clock::now();
  const long long first_done = done;
  done = RunRounds<InstanceResult>(*world, n, done, sampler->study().chunk_size, checkpoint, "montecarlo",
                                   "montecarlo",
                                   [&](long long begin, long long end) {
                                     robustness::RunOptions opts;
                                     opts.threads = threads;
                                     return robustness::RunSamples(*sampler, begin, end, opts);
                                   });
  const double sim_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
  if (done < 0) return kExitFailure;
  if (!world->root()) return done < n ? kExitFailure : kExitOk;

  try {
    checkpoint->Close();
    const RecordFile<InstanceResult>& store = checkpoint->records();
    if (done < n) {  // interrupted: what is done is on disk, and in samples.csv
      WriteSamplesCsv(*out, *sampler, store);
      return StoppedEarly("montecarlo", done, n, *out);
    }
    const robustness::Summary summary = robustness::Summarize(*sampler, store);
    const nlohmann::json report =
        robustness::ReportJson(*sampler, store, summary, ReplayPrefix(a, sampler->study().seed));
    out->WriteJson("report.json", report);
    WriteSamplesCsv(*out, *sampler, store);
    checkpoint->Remove();
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const SimOptions& sim = sampler->nominal().simulation;
    // Timing lives apart from report.json, which must not depend on how the run was spread.
    out->WriteJson("run.json",
              {{"samples", n},
               {"samples_this_run", n - first_done},
               {"ranks", world->size()},
               {"threads_per_rank", threads},
               {"simulation_wall_time_s", sim_s},
               {"total_wall_time_s", wall_s},
               {"rank0_cpu_time_s", static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC},
               {"samples_per_second", sim_s > 0 ? (n - first_done) / sim_s : 0.0},
               {"instance_steps_per_second",
                sim_s > 0 ? static_cast<double>(n - first_done) * static_cast<double>(sim.steps()) / sim_s
                          : 0.0},
               {"flight_duration_s", sim.t_end - sim.t_start},
               {"dt_s", sim.dt}});
    std::string figures;  // only the figures that were made are named as written
    if (!a.no_plots) {
      if (RunPlotScript(*out, "robustness_histograms.py", {"{in}", "{out}"}, {"histograms.png"})) {
        figures += ", histograms.png";
      }
      if (RunPlotScript(*out, "robustness_sensitivity.py", {"{in}", "{out}"}, {"sensitivity.png"})) {
        figures += ", sensitivity.png";
      }
    }
    out->Finish();
    PrintSummary(report, summary, wall_s);
    std::cout << "wrote " << (*out / "report.json").string() << ", samples.csv, run.json"
              << figures << '\n';
  } catch (const std::exception& e) {
    std::cerr << "ftquad montecarlo: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void AddMontecarloCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<MontecarloArgs>();
  CLI::App* cmd = app.add_subcommand(
      "montecarlo", "Robustness study: many samples of uncertain plants and disturbances "
                    "(runs on several ranks under mpirun)");
  cmd->add_option("--scenario", args->scenario, "Scenario file (YAML); default: built-in paper scenario");
  cmd->add_option("--study", args->study, "Study file (YAML): uncertain parameters, disturbances")
      ->required();
  // Checked here for being whole numbers; their ranges are the study's rules (Study::Validate),
  // which name the flag.
  const long long kAny = std::numeric_limits<long long>::max();
  cmd->add_option("--samples", args->samples, "Number of samples (default: the study's samples)")
      ->check(WholeNumberIn(-kAny, kAny, "samples"));
  cmd->add_option("--seed", args->seed, "Seed; sample i is a pure function of (seed, i) (default: the study's)")
      ->check(WholeNumberIn(-kAny, kAny, "seed"));
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--set", args->overrides, "Override a scenario key: key.path=value (repeatable)");
  cmd->add_option("--threads", args->threads, "TBB threads per process (default: all cores / ranks per node)")
      ->check(WholeNumberIn(0, kMaxThreads, "threads"));
  cmd->add_option("--replay", args->replay,
                  "Replay sample I alone and write its summary.json and trajectory.csv")
      ->check(WholeNumberIn(0, std::numeric_limits<long long>::max(), "replay"));
  cmd->add_flag("--no-plots", args->no_plots, "Skip the PNG figures");
  AddForceFlag(cmd, args->force);
  cmd->add_flag("--resume", args->resume,
                "Continue the interrupted study in --out from its samples.ckpt (same bytes as one run)");
  cmd->callback([args, &run] { run = [args] { return RunMontecarlo(*args); }; });
}

FTQ_REGISTER_COMMAND(AddMontecarloCommand);

}  // namespace ftq::cli
