// ftquad verify [--scenario FILE] [--config FILE] --samples N --seed S --out DIR [--shells K]
//               [--set key.path=value ...] [--option key.path=value ...] [--replay I] ...
//
// Monte-Carlo verification of the fixed-time claim (docs/verify-reference.md): N initial conditions
// around the scenario's start (regulation to a set-point by default), their settling times against
// the three bounds of SPEC §5a (--bound picks the one of the summary line and the falsifier), a
// Clopper–Pearson bound on the violation probability per bound, an NLopt search for the
// worst case from the worst samples, and an empirical check of inequality (41) with fitted RBF
// networks. Writes DIR/report.json, DIR/samples.csv, DIR/worst_scenario.yaml and two figures.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "commands.h"
#include "ftq/result_record.h"
#include "ftq/limits.h"
#include "ftq/scenario_io.h"
#include "ftq/verify/falsify.h"
#include "ftq/verify/lyapunov.h"
#include "ftq/verify/settling_study.h"
#include "ftq/verify/report.h"
#include "ftq/verify/run.h"
#include "ftq/yaml_fields.h"
#include "mpi_shard.h"
#include "study_stream.h"
#include "output.h"

namespace ftq::cli {
namespace {

using verify::SampleOutcome;
using verify::VerifyProblem;


struct VerifyArgs {
  std::string scenario, config, out;
  std::vector<std::string> overrides, options;
  std::optional<long long> replay;
  verify::VerifyFlags flags;  ///< the flags that set option keys (verify/run.h: MakeVerifyProblem)
  bool no_plots = false;
  bool force = false;
  bool resume = false;
};

void WriteSamplesCsv(OutputDir& out, const VerifyProblem& p, const verify::OutcomeStore& outs) {
  CsvWriter csv(out, "samples.csv", verify::SamplesCsvHeader());
  outs.ForEach([&](long long, const SampleOutcome& o) { csv.Row(verify::SamplesCsvCells(p, o)); });
  csv.Commit();
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// The checkpoint's first line: everything that determines the outcomes (scenario and options by
/// content, minus the thread count), so that --resume continues only the same study.
std::string CheckpointHeader(const VerifyProblem& p) {
  nlohmann::json options = verify::VerifyOptionsToJson(p.options);
  options.erase("threads");
  Sha256 inputs;
  inputs.Update(ScenarioToJson(p.scenario).dump() + options.dump());
  return nlohmann::json{{"format", "ftquad-verify-checkpoint/1"},
                        {"record_bytes", sizeof(SampleOutcome)},
                        {"samples", p.options.samples},
                        {"inputs_sha256", inputs.HexDigest()}}
      .dump();
}

/// --replay I: sample I alone with its trajectory recorded.
int RunReplay(const VerifyProblem& p, long long index, OutputDir& out) {
  const OffsetVector d =
      SampleOffsets(p.options.sampling, static_cast<std::uint64_t>(p.options.seed),
                            static_cast<std::uint64_t>(index));
  const auto stream = static_cast<std::uint64_t>(index);
  BatchProblem pb = verify::MakeBatch(p, {d}, {stream});
  pb.record = {0};
  const BatchResult res = SimulateBatch(pb, BatchOptions{p.options.threads});
  const SampleOutcome o = verify::Classify(p, res.instances[0], d, index, stream);
  nlohmann::json j = verify::OutcomeToJson(p, o);
  j["format"] = "ftquad-verify-sample/2";
  if (p.has_bound()) {
    j["T_max"] = {{"position", p.bounds.position.T_max}, {"attitude", p.bounds.attitude.T_max}};
    j["T_max_corrected"] = {{"position", p.bounds.position.T_max_corrected},
                            {"attitude", p.bounds.attitude.T_max_corrected}};
    j["T_star"] = {{"position", p.bounds.position.T_star}, {"attitude", p.bounds.attitude.T_star}};
  } else {  // pid, se3, μ = ν = 1 (SPEC §7)
    j["T_max"] = j["T_max_corrected"] = j["T_star"] = nullptr;
    j["no_bound"] = p.no_bound;
  }
  out.WriteJson("sample.json", j);
  CsvWriter csv(out, "trajectory.csv", kRecordHeader);
  for (const RecordRow& row : res.recordings[0].rows) csv.Row(row.data(), kRecordColumns);
  csv.Commit();
  out.Write("scenario.yaml", ScenarioToYaml(verify::ReplayScenario(p, d)));
  out.Finish();
  std::cout << "sample " << index << ": " << verify::StatusName(o.status) << ", verdict "
            << verify::VerdictName(p.verdict(o.verdicts)) << "\nwrote " << (out / "sample.json").string()
            << ", " << (out / "trajectory.csv").string() << " and " << (out / "scenario.yaml").string()
            << "\n";
  return kExitOk;
}

void PrintSummary(const VerifyProblem& p, const verify::VerifySummary& s, double mc_worst_score,
                  const verify::FalsificationResult& f, const verify::Timing& t) {
  const verify::BoundSummary& sel = s.selected();  // the summary line's bound
  auto stats = [](const Stats& ts) {
    if (ts.count == 0) return std::string("none settled");
    char b[200];
    std::snprintf(b, sizeof(b), "max %.3f mean %.3f p50 %.3f p95 %.3f p99 %.3f s (n = %lld)", ts.max,
                  ts.mean, ts.p50, ts.p95, ts.p99, ts.count);
    return std::string(b);
  };
  if (!p.has_bound()) {
    std::printf("no bound: %s; horizon %.6g s (settling statistics only)\n", p.no_bound.c_str(),
                p.horizon);
  } else {
    std::printf("bounds (position / attitude): printed T_max %.6g / %.6g s, corrected T_max %.6g / %.6g s, "
                "T* %.6g / %.6g s; horizon %.6g s\n",
                p.bounds.position.T_max, p.bounds.attitude.T_max, p.bounds.position.T_max_corrected,
                p.bounds.attitude.T_max_corrected, p.bounds.position.T_star, p.bounds.attitude.T_star,
                p.horizon);
  }
  std::printf("samples %lld: settled %lld, not settled %lld, diverged %lld\n", s.samples, s.settled,
              s.not_settled, s.diverged);
  for (BoundKind kind : kBoundKinds) {
    if (!p.has_bound()) break;
    const verify::BoundSummary& b = s.by_bound[static_cast<size_t>(kind)];
    std::string from = "none violated";
    if (b.first_violation_initial_error) {
      char f[160];
      std::snprintf(f, sizeof(f), "violated from |xi1(0)| = %.4g m on (%lld of the %lld samples from there)",
                    *b.first_violation_initial_error, b.violations, b.samples_from_first_violation);
      from = f;
    }
    std::printf("  against %-9s holds %lld, violations %lld (position %lld, attitude %lld), inconclusive "
                "%lld, P(violation) <= %.4g; %s\n",
                BoundKindName(kind), b.holds, b.violations, b.position_violations, b.attitude_violations,
                b.inconclusive, b.violation_upper_bound, from.c_str());
  }
  if (p.has_bound()) {
    std::printf("verdicts (%s bound): holds %lld, violations %lld, inconclusive %lld\n",
                BoundKindName(s.bound), sel.holds, sel.violations, sel.inconclusive);
  }
  std::printf("settling time (both): %s\n", stats(s.settling).c_str());
  std::printf("  position (%lld settled): %s\n", s.position.settled, stats(s.position.settling).c_str());
  std::printf("  attitude (%lld settled): %s\n", s.attitude.settled, stats(s.attitude.settling).c_str());
  if (p.has_bound()) {
    std::printf("P(violation of the %s bound) in [%.4g, %.4g] at confidence %.3g each side (conclusive "
                "samples); <= %.4g counting inconclusive as violations\n",
                BoundKindName(s.bound), sel.violation_lower_bound, sel.violation_upper_bound,
                p.options.statistics.confidence, sel.violation_upper_bound_conservative);
  }
  if (f.best_run >= 0) {
    std::printf("falsification: %lld simulations, worst score %.6g (Monte-Carlo worst %.6g)\n",
                f.simulations, f.runs[f.best_run].best.score, mc_worst_score);
  }
  std::printf("wall time: Monte Carlo %.1f s, falsification %.1f s, Lyapunov %.1f s\n", t.monte_carlo_s,
              t.falsification_s, t.lyapunov_s);
}

int RunVerify(const VerifyArgs& a) {
  // Under mpirun every rank parses the same inputs and runs its shard of the samples; rank 0
  // gathers the outcomes and does the rest (statistics, falsification, Lyapunov check, outputs),
  // which are therefore the same bytes as a single-process run's.
  std::unique_ptr<MpiWorld> world;
  try {
    world = std::make_unique<MpiWorld>();
  } catch (const std::exception& e) {
    std::cerr << "ftquad verify: " << e.what() << '\n';
    return kExitFailure;
  }
  const bool root = world->root();
  VerifyProblem p;
  try {
    p = verify::MakeVerifyProblem(verify::LoadVerifyScenario(a.scenario, a.overrides), a.config, a.options,
                                  a.flags, a.scenario, a.overrides);
  } catch (const std::invalid_argument& e) {  // ConfigError: bad input
    if (root) std::cerr << "ftquad verify: " << e.what() << '\n';
    return kExitBadInput;
  }
  try {
    if (a.replay) {
      if (!root) return kExitOk;  // a replay is one simulation: rank 0 alone
      const auto out = OpenOutputDir(a.out, a.force, {"sample.json", "trajectory.csv", "scenario.yaml"});
      out->RecordInput(a.scenario);
      out->RecordInput(a.config);
      return RunReplay(p, *a.replay, *out);
    }
    OpenedStudy<SampleOutcome> study = OpenStudy<SampleOutcome>(
        *world, "verify", a.out, a.force, a.resume,
        {"report.json", "run.json", "samples.csv", "worst_scenario.yaml", "settling_vs_initial_error.png",
         "settling_hist.png"},
        {a.scenario, a.config}, [&] { return CheckpointHeader(p); });
    if (study.exit != kExitOk) return study.exit;
    OutputDir* out = study.out.get();
    Checkpoint<SampleOutcome>* checkpoint = study.checkpoint.get();
    long long done = study.done;
    // threads per rank for the Monte Carlo (the options, which go into report.json, stay as given)
    VerifyProblem shard = p;
    if (world->size() > 1 && shard.options.threads == 0) shard.options.threads = world->DefaultThreads();
    verify::Timing timing;
    timing.threads = shard.options.threads;
    timing.ranks = world->size();

    auto t0 = std::chrono::steady_clock::now();
    const long long n = p.options.samples;
    done = RunRounds<SampleOutcome>(*world, n, done, p.options.chunk, checkpoint, "verify: samples", "verify",
                                    [&](long long begin, long long end) {
                                      return verify::RunSettlingStudyRange(shard, begin, end);
                                    });
    if (done < 0) return kExitFailure;
    if (!root) return done < n ? kExitFailure : kExitOk;
    checkpoint->Close();
    // The reduction, the falsifier's starts and the Lyapunov check's runs stream the outcomes
    // from the checkpoint (a few doubles per sample held, never every outcome), as montecarlo's
    // and the Python module's.
    const RecordFile<SampleOutcome>& outcomes = checkpoint->records();
    if (done < n) {  // interrupted: what is done is on disk, and in samples.csv
      WriteSamplesCsv(*out, p, outcomes);
      return StoppedEarly("verify", done, n, *out);
    }
    timing.monte_carlo_s = Seconds(t0);
    const verify::Verification v =
        verify::CompleteVerification(p, outcomes, [](const std::string& line) { std::cerr << line << '\n'; });
    timing.falsification_s = v.falsification_s;
    timing.lyapunov_s = v.lyapunov_s;
    out->WriteJson("report.json", v.report);
    out->WriteJson("run.json", verify::TimingToJson(timing));
    WriteSamplesCsv(*out, p, outcomes);
    checkpoint->Remove();
    // The worst case found (falsification if it beat the Monte Carlo) as a plain scenario.
    if (v.worst) out->Write("worst_scenario.yaml", ScenarioToYaml(verify::ReplayScenario(p, *v.worst)));
    PrintSummary(p, v.summary, v.monte_carlo_worst_score, v.falsification, timing);
    if (!a.no_plots) {
      RunPlotScript(*out, "verify_settling.py", {"{in}", "{out}"}, {"settling_vs_initial_error.png"});
      RunPlotScript(*out, "verify_hist.py", {"{in}", "{out}"}, {"settling_hist.png"});
    }
    out->Finish();
    std::cout << "wrote " << (*out / "report.json").string() << ", samples.csv, worst_scenario.yaml"
              << (a.no_plots ? "" : ", settling_vs_initial_error.png, settling_hist.png") << "\n";
  } catch (const std::exception& e) {
    std::cerr << "ftquad verify: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void AddVerifyCommand(CLI::App& app, Runner& run) {
  auto a = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify", "Monte-Carlo settling times against T_max, Clopper-Pearson bound, falsification, Lyapunov check");
  cmd->add_option("--scenario", a->scenario, "Scenario file (YAML); default: regulation to the origin, 20 s");
  cmd->add_option("--config", a->config, "Verify options file (YAML, docs/verify-reference.md)");
  cmd->add_option("--out", a->out, "Output directory")->required();
  // Integer flags are checked here for being whole numbers; their ranges are the options' rules
  // (VerifyOptions::Validate), which name the flag.
  const long long kAny = std::numeric_limits<long long>::max(), kInt = std::numeric_limits<int>::max();
  cmd->add_option("--samples", a->flags.samples, "Monte-Carlo samples N (default 1000)")
      ->check(WholeNumberIn(-kAny, kAny, "samples"));
  cmd->add_option("--seed", a->flags.seed, "Seed; sample i is a function of (seed, i) (default 1)")
      ->check(WholeNumberIn(-kAny, kAny, "seed"));
  cmd->add_option("--shells", a->flags.shells, "Shell mode: K initial-error sizes on a log grid (0 = box)")
      ->check(WholeNumberIn(-kInt, kInt, "shells"));
  cmd->add_option("--mode", a->flags.mode, "Sampling: uniform or sobol");
  cmd->add_option("--bound", a->flags.bound,
                  "Bound of the summary and the falsifier: printed (default), corrected or tight");
  cmd->add_option("--position-tol", a->flags.position_tol, "Settling tolerance on |xi1| [m] (default 0.05)");
  cmd->add_option("--attitude-tol", a->flags.attitude_tol, "Settling tolerance on |Z1| [rad] (default 0.02)");
  cmd->add_option("--confidence", a->flags.confidence, "Confidence of the Clopper-Pearson bound (default 0.95)");
  cmd->add_option("--falsify", a->flags.falsify, "Falsification starts (0 = off, default 4)")
      ->check(WholeNumberIn(-kInt, kInt, "falsification.starts"));
  cmd->add_option("--lyapunov-runs", a->flags.lyapunov_runs, "Runs for the Lyapunov check (0 = off, default 4)")
      ->check(WholeNumberIn(-kInt, kInt, "lyapunov.runs"));
  cmd->add_option("--threads", a->flags.threads, "Worker threads (0 = all cores)")
      ->check(WholeNumberIn(0, kMaxThreads, "threads"));
  cmd->add_option("--set", a->overrides, "Override a scenario key: key.path=value (repeatable)");
  cmd->add_option("--option", a->options, "Override a verify option: key.path=value (repeatable)");
  cmd->add_option("--replay", a->replay, "Simulate sample I alone, with its trajectory recorded")
      ->check(WholeNumberIn(0, kAny, "replay"));
  cmd->add_flag("--no-plots", a->no_plots, "Skip the figures");
  AddForceFlag(cmd, a->force);
  cmd->add_flag("--resume", a->resume,
                "Continue the interrupted Monte Carlo in --out from its samples.ckpt (same bytes as one run)");
  cmd->callback([a, &run] { run = [a] { return RunVerify(*a); }; });
}

FTQ_REGISTER_COMMAND(AddVerifyCommand);

}  // namespace ftq::cli
