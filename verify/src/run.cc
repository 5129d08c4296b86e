#include "ftq/verify/run.h"

#include <chrono>

#include "ftq/limits.h"
#include "ftq/result_record.h"
#include "ftq/scenario_io.h"

namespace ftq::verify {
namespace {

/// Regulation to the origin for 20 s: what `ftquad verify` checks when no scenario is given.
constexpr const char* kBuiltinRegulation =
    "name: regulation\n"
    "trajectory: {type: setpoint, position: [0, 0, 0]}\n"
    "simulation: {t_end: 20}\n";

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::vector<FlagValue> FlagOverrides(const VerifyFlags& f) {
  std::vector<FlagValue> o;
  auto add = [&](const char* flag, const char* key, const auto& v) {
    if (v) o.push_back({flag, std::string(key) + "=" + nlohmann::json(*v).dump()});
  };
  add("--samples", "samples", f.samples);
  add("--seed", "seed", f.seed);
  add("--shells", "sampling.shells", f.shells);
  add("--falsify", "falsification.starts", f.falsify);
  add("--lyapunov-runs", "lyapunov.runs", f.lyapunov_runs);
  add("--threads", "threads", f.threads);
  add("--position-tol", "settling.position", f.position_tol);
  add("--attitude-tol", "settling.attitude", f.attitude_tol);
  add("--confidence", "statistics.confidence", f.confidence);
  if (f.mode) o.push_back({"--mode", "sampling.mode=" + *f.mode});
  if (f.bound) o.push_back({"--bound", "bound=" + *f.bound});
  return o;
}

void SetReplayPrefixes(VerifyProblem& p, const std::string& scenario_file, const std::string& config_file,
                       const std::vector<std::string>& overrides,
                       const std::vector<std::string>& option_overrides) {
  p.replay_prefix = "ftquad verify";
  p.simulate_prefix = "ftquad simulate";
  if (!scenario_file.empty()) {
    p.replay_prefix += " --scenario " + ShellWord(scenario_file);
    p.simulate_prefix += " --scenario " + ShellWord(scenario_file);
  } else {  // the built-in regulation scenario, spelled as overrides of simulate's default
    p.simulate_prefix +=
        " --set name=regulation --set trajectory.type=setpoint --set 'trajectory.position=[0,0,0]'"
        " --set simulation.t_end=20";
  }
  if (!config_file.empty()) p.replay_prefix += " --config " + ShellWord(config_file);
  for (const std::string& set : overrides) {
    p.replay_prefix += " --set " + ShellWord(set);
    p.simulate_prefix += " --set " + ShellWord(set);
  }
  for (const std::string& opt : option_overrides) {
    // the thread count changes no sample: equivalent runs print the same replay
    if (opt.rfind("threads=", 0) != 0) p.replay_prefix += " --option " + ShellWord(opt);
  }
}

}  // namespace

Scenario LoadVerifyScenario(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return ParseScenario(kBuiltinRegulation, "(built-in regulation scenario)", overrides);
  return LoadScenario(path, overrides);
}

VerifyProblem MakeVerifyProblem(const Scenario& s, const std::string& config_file,
                                const std::vector<std::string>& option_overrides, const VerifyFlags& flags,
                                const std::string& scenario_file,
                                const std::vector<std::string>& scenario_overrides) {
  const std::vector<FlagValue> flag_values = FlagOverrides(flags);
  const VerifyOptions o = LoadVerifyOptions(config_file, option_overrides, flag_values);
  RequireStudySize(static_cast<double>(o.samples), static_cast<double>(s.simulation.steps()));
  VerifyProblem p;
  try {
    p = VerifyProblem::Make(s, o);
  } catch (const ConfigError&) {
    throw;
  } catch (const FieldError& e) {  // a rule across scenario and options: point into the options file
    const std::string where = config_file.empty() ? "(default verify options)" : WhereInFile(config_file, e.path());
    throw ConfigError(where, e.path(), e.what());
  }
  std::vector<std::string> assignments = option_overrides;
  for (const FlagValue& f : flag_values) assignments.push_back(f.assignment);
  SetReplayPrefixes(p, scenario_file, config_file, scenario_overrides, assignments);
  return p;
}

Verification CompleteVerification(const VerifyProblem& p, const OutcomeStore& store,
                                  const std::function<void(const std::string&)>& note) {
  Verification v;
  v.summary = Summarize(p, store);

  auto t0 = std::chrono::steady_clock::now();
  if (note && p.options.falsification.starts > 0) {
    note("verify: falsification, " + std::to_string(p.options.falsification.starts) +
         " searches of up to " + std::to_string(p.options.falsification.evaluations) + " simulations");
  }
  v.falsification = FalsifySettling(p, store);
  v.falsification_s = Seconds(t0);

  t0 = std::chrono::steady_clock::now();
  if (note && p.options.lyapunov.runs > 0) {
    note("verify: Lyapunov check on " + std::to_string(p.options.lyapunov.runs) + " runs");
  }
  v.lyapunov = RunLyapunovCheck(p, store);
  v.lyapunov_s = Seconds(t0);

  v.report = ReportToJson(p, store, v.summary, &v.falsification, &v.lyapunov);
  const FalsificationResult& f = v.falsification;
  if (v.summary.worst >= 0) {
    const SampleOutcome worst = store.At(v.summary.worst);
    v.monte_carlo_worst_score = worst.score;
    const bool falsifier_wins = f.best_run >= 0 && f.runs[f.best_run].best.score > worst.score;
    v.worst = falsifier_wins ? f.runs[f.best_run].best.offsets : worst.offsets;
  }
  return v;
}

std::string SamplesCsvHeader() {
  std::string header = "index,shell";
  for (const char* n : kOffsetNames) header += std::string(",") + n;
  header += ",initial_position_error,status,position_settled,position_settling_time,attitude_settled,"
            "attitude_settling_time,verdict,score,diverged_at,cause";
  for (BoundKind b : kBoundKinds) header += std::string(",verdict_") + BoundKindName(b);
  return header;
}

std::vector<CsvCell> SamplesCsvRow(const VerifyProblem& p, const SampleOutcome& o) {
  std::vector<CsvCell> c{CsvCell::Whole(o.index), o.shell >= 0 ? CsvCell::Whole(o.shell) : CsvCell{}};
  for (double d : o.offsets) c.push_back(CsvCell::Number(d));
  c.push_back(CsvCell::Number(o.initial_position_error));
  c.push_back(CsvCell::Text(StatusName(o.status)));
  c.push_back(CsvCell::Whole(o.position.settled ? 1 : 0));
  c.push_back(o.position.settled ? CsvCell::Number(o.position.settling_time) : CsvCell{});
  c.push_back(CsvCell::Whole(o.attitude.settled ? 1 : 0));
  c.push_back(o.attitude.settled ? CsvCell::Number(o.attitude.settling_time) : CsvCell{});
  c.push_back(CsvCell::Text(VerdictName(p.verdict(o.verdicts))));
  c.push_back(CsvCell::Number(o.score));
  const bool div = o.status == SampleStatus::kDiverged;
  c.push_back(div ? CsvCell::Number(o.diverged_at) : CsvCell{});
  c.push_back(div ? CsvCell::Text(CauseName(o.cause)) : CsvCell{});
  for (Verdict v : o.verdicts) c.push_back(CsvCell::Text(VerdictName(v)));
  return c;
}

std::vector<std::string> SamplesCsvCells(const VerifyProblem& p, const SampleOutcome& o) {
  return CellTexts(SamplesCsvRow(p, o));
}

}  // namespace ftq::verify
