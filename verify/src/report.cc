#include "ftq/verify/report.h"

#include <algorithm>

#include "ftq/result_record.h"
#include "ftq/scenario_io.h"
#include "ftq/verify/bound_report.h"

namespace ftq::verify {
namespace {

/// {"printed": "holds", "corrected": ..., "tight": ...}.
nlohmann::json VerdictsToJson(const BoundVerdicts& v) {
  nlohmann::json j = nlohmann::json::object();
  for (BoundKind b : kBoundKinds) j[BoundKindName(b)] = VerdictName(v[static_cast<size_t>(b)]);
  return j;
}

nlohmann::json SubsystemOutcomeToJson(const SubsystemOutcome& s) {
  return {{"settled", s.settled},
          {"settling_time", s.settled ? nlohmann::json(s.settling_time) : nlohmann::json(nullptr)},
          {"verdict", VerdictName(s.verdict)},
          {"verdicts", VerdictsToJson(s.verdicts)}};
}

nlohmann::json BoundSummaryToJson(const BoundSummary& b, const OutcomeStore& outcomes) {
  const auto opt = [](bool has, auto v) { return has ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const bool any = b.first_violation_initial_error.has_value();
  return {{"position_s", b.position_s},
          {"attitude_s", b.attitude_s},
          {"holds", b.holds},
          {"violations", b.violations},
          {"inconclusive", b.inconclusive},
          {"position_violations", b.position_violations},
          {"attitude_violations", b.attitude_violations},
          {"violation_upper_bound", b.violation_upper_bound},
          {"violation_upper_bound_conservative", b.violation_upper_bound_conservative},
          {"violation_lower_bound", b.violation_lower_bound},
          {"first_violation_initial_error", OrNull(b.first_violation_initial_error)},
          {"first_violation_sample", opt(any, any ? outcomes.At(b.first_violation).index : 0)},
          {"first_violation_shell", opt(b.first_violation_shell >= 0, b.first_violation_shell)},
          {"samples_from_first_violation", opt(any, b.samples_from_first_violation)}};
}

nlohmann::json SubsystemSummaryToJson(const VerifyProblem& p, const SubsystemSummary& s) {
  return {{"T_max", p.has_bound() ? nlohmann::json(s.T_max) : nlohmann::json(nullptr)},           {"settled", s.settled},
          {"not_settled", s.not_settled}, {"violations", s.violations},
          {"inconclusive", s.inconclusive}, {"settling_time", StatsToJson(s.settling)}};
}

nlohmann::json Vec(const Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

nlohmann::json FalsificationToJson(const VerifyProblem& p, const FalsificationResult& f) {
  nlohmann::json dims = nlohmann::json::array();
  for (int d : f.dims) dims.push_back(kOffsetNames[d]);
  nlohmann::json runs = nlohmann::json::array();
  for (const FalsificationRun& r : f.runs) {
    runs.push_back({{"start_sample", r.start_sample},
                    {"start_score", r.search.start_value},
                    {"best_score", r.search.best_value},
                    {"confirmed_score", r.best.score},
                    {"evaluations", r.search.evaluations},
                    {"failed", r.search.failed},
                    {"stop", r.search.stop},
                    {"best", OutcomeToJson(p, r.best)}});
  }
  nlohmann::json best = nullptr;
  if (f.best_run >= 0) best = OutcomeToJson(p, f.runs[f.best_run].best);
  return {{"ran", !f.runs.empty()},
          {"algorithm", p.options.falsification.algorithm},
          {"dimensions", dims},
          {"simulations", f.simulations},
          {"failed", f.failed},
          {"best_run", f.best_run >= 0 ? nlohmann::json(f.best_run) : nlohmann::json(nullptr)},
          {"worst", best},
          {"runs", runs}};
}

}  // namespace

Scenario ReplayScenario(const VerifyProblem& p, const OffsetVector& offsets) {
  Scenario s = p.scenario;
  s.initial = ApplyOffsets(p.scenario.initial, offsets);
  return s;
}

std::vector<std::string> ReplayOverrides(const VerifyProblem& p, const OffsetVector& offsets) {
  const InitialState s = ApplyOffsets(p.scenario.initial, offsets);
  // nlohmann::json prints the shortest text that reads back to the same double.
  return {"initial.position=" + Vec(s.position).dump(), "initial.velocity=" + Vec(s.velocity).dump(),
          "initial.attitude=" + Vec(s.attitude).dump(), "initial.body_rates=" + Vec(s.body_rates).dump()};
}

nlohmann::json OutcomeToJson(const VerifyProblem& p, const SampleOutcome& o) {
  const InitialState s = ApplyOffsets(p.scenario.initial, o.offsets);
  nlohmann::json offsets = nlohmann::json::object();
  for (int i = 0; i < kOffsetDims; ++i) offsets[kOffsetNames[i]] = o.offsets[i];
  // the result record (ftq/result_record.h) of the run, then verify's own fields beside it
  InstanceResult run;
  run.status = o.status == SampleStatus::kDiverged ? Status::kDiverged : Status::kOk;
  run.diverged_at = o.diverged_at;
  run.cause = o.cause;
  run.cause_value = o.cause_value;
  run.metrics = o.metrics;
  ReplayRecord replay;
  if (o.index >= 0) {
    const std::string i = std::to_string(o.index);
    replay = {p.replay_prefix + " --replay " + i + " --out replay-" + i,
              static_cast<std::uint64_t>(p.options.seed), o.index};
  } else {
    replay.command = p.simulate_prefix;
    for (const std::string& set : ReplayOverrides(p, o.offsets)) replay.command += " --set " + ShellWord(set);
    replay.command += " --out DIR";
  }
  nlohmann::json j = ResultRecordJson(run, p.scenario.simulation, replay);
  const nlohmann::json own = {
      {"index", o.index >= 0 ? nlohmann::json(o.index) : nlohmann::json(nullptr)},
      {"shell", o.shell >= 0 ? nlohmann::json(o.shell) : nlohmann::json(nullptr)},
      {"offsets", offsets},
      {"initial",
       {{"position", Vec(s.position)},
        {"velocity", Vec(s.velocity)},
        {"attitude", Vec(s.attitude)},
        {"body_rates", Vec(s.body_rates)}}},
      {"initial_position_error", o.initial_position_error},
      {"settling_status", StatusName(o.status)},
      {"position", SubsystemOutcomeToJson(o.position)},
      {"attitude", SubsystemOutcomeToJson(o.attitude)},
      {"verdict", VerdictName(o.verdict)},
      {"verdicts", VerdictsToJson(o.verdicts)},
      {"score", o.score},
      {"cause_value", o.status == SampleStatus::kDiverged ? nlohmann::json(o.cause_value) : nlohmann::json(nullptr)},
      {"replay_set", ReplayOverrides(p, o.offsets)},
      {"noise_stream", o.stream},
  };
  j.update(own);
  if (o.index >= 0) {
    j["replay_sample"] = {{"seed", p.options.seed},
                          {"index", o.index},
                          {"mode", kSampleModeNames[static_cast<size_t>(p.options.sampling.mode)]}};
  }
  return j;
}

nlohmann::json TimingToJson(const Timing& t) {
  return {{"monte_carlo_s", t.monte_carlo_s},
          {"falsification_s", t.falsification_s},
          {"lyapunov_s", t.lyapunov_s},
          {"threads", t.threads},
          {"ranks", t.ranks}};
}

nlohmann::json ReportToJson(const VerifyProblem& p, const std::vector<SampleOutcome>& outcomes,
                            const VerifySummary& s, const FalsificationResult* falsification,
                            const LyapunovReport* lyapunov) {
  return ReportToJson(p, VectorRecords<SampleOutcome>(outcomes), s, falsification, lyapunov);
}

nlohmann::json ReportToJson(const VerifyProblem& p, const OutcomeStore& outcomes, const VerifySummary& s,
                            const FalsificationResult* falsification, const LyapunovReport* lyapunov) {
  nlohmann::json causes = nlohmann::json::object();
  for (const auto& [name, count] : s.divergence_causes) causes[name] = count;
  nlohmann::json by_bound = nlohmann::json::object();
  for (BoundKind b : kBoundKinds) {
    by_bound[BoundKindName(b)] = BoundSummaryToJson(s.by_bound[static_cast<size_t>(b)], outcomes);
  }
  // report.json holds nothing that depends on how the run was spread (threads: run.json)
  nlohmann::json options = VerifyOptionsToJson(p.options);
  options.erase("threads");
  const bool bound = p.has_bound();  // verdicts and violation statistics only against a T_max
  nlohmann::json j = {
      {"format", "ftquad-verify-report/2"},
      {"T_max", bound ? nlohmann::json(std::max(p.bounds.position.T_max, p.bounds.attitude.T_max))
                      : nlohmann::json(nullptr)},
      {"bounds", bound ? FixedTimeBoundsToJson(p.bounds) : nlohmann::json(nullptr)},
      {"no_bound", bound ? nlohmann::json(nullptr) : nlohmann::json(p.no_bound)},
      {"controller_type", kControllerTypeNames[static_cast<int>(p.scenario.controller.type)]},
      {"bound", bound ? nlohmann::json(BoundKindName(s.bound)) : nlohmann::json(nullptr)},
      {"by_bound", bound ? by_bound : nlohmann::json(nullptr)},
      {"horizon", p.horizon},
      {"resolution", p.scenario.simulation.dt},
      {"tolerances", {{"position", p.options.settling.position}, {"attitude", p.options.settling.attitude}}},
      {"samples", s.samples},
      {"settled", s.settled},
      {"not_settled", s.not_settled},
      {"diverged", s.diverged},
      {"holds", s.holds},
      {"violations", s.violations},
      {"inconclusive", s.inconclusive},
      {"settling_time", StatsToJson(s.settling)},
      {"position", SubsystemSummaryToJson(p, s.position)},
      {"attitude", SubsystemSummaryToJson(p, s.attitude)},
      {"confidence", s.confidence},
      {"violation_upper_bound", bound ? nlohmann::json(s.violation_upper_bound) : nlohmann::json(nullptr)},
      {"violation_upper_bound_conservative",
       bound ? nlohmann::json(s.violation_upper_bound_conservative) : nlohmann::json(nullptr)},
      {"violation_lower_bound", bound ? nlohmann::json(s.violation_lower_bound) : nlohmann::json(nullptr)},
      {"epsilon", s.epsilon},
      {"samples_needed", s.samples_needed},
      {"divergence_causes", causes},
      {"worst", s.worst >= 0 ? OutcomeToJson(p, outcomes.At(s.worst)) : nlohmann::json(nullptr)},
      {"falsification", falsification ? FalsificationToJson(p, *falsification) : nlohmann::json(nullptr)},
      {"lyapunov", lyapunov ? LyapunovReportToJson(*lyapunov) : nlohmann::json(nullptr)},
      {"options", options},
      {"scenario", ScenarioToJson(p.scenario)},
  };
  return j;
}

}  // namespace ftq::verify
