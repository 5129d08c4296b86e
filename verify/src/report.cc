#include "ftq/verify/report.h"

#include <algorithm>

#include "ftq/result_record.h"
#include "ftq/scenario_io.h"
#include "ftq/verify/bound_report.h"

namespace ftq::verify {
namespace {

/// `v` where it applies, else null.
template <class T>
nlohmann::json NullUnless(bool applies, const T& v) {
  return applies ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// {"printed": "holds", "corrected": ..., "tight": ...}.
nlohmann::json VerdictsToJson(const BoundVerdicts& v) {
  nlohmann::json j = nlohmann::json::object();
  for (BoundKind b : kBoundKinds) j[BoundKindName(b)] = VerdictName(v[static_cast<size_t>(b)]);
  return j;
}

nlohmann::json SubsystemOutcomeToJson(const VerifyProblem& p, const SubsystemOutcome& s) {
  return {{"settled", s.settled},
          {"settling_time", NullUnless(s.settled, s.settling_time)},
          {"verdict", VerdictName(p.verdict(s.verdicts))},
          {"verdicts", VerdictsToJson(s.verdicts)}};
}

nlohmann::json BoundSummaryToJson(const BoundSummary& b, const OutcomeStore& outcomes) {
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
          {"first_violation_sample", NullUnless(any, any ? outcomes.At(b.first_violation).index : 0)},
          {"first_violation_shell", NullUnless(b.first_violation_shell >= 0, b.first_violation_shell)},
          {"samples_from_first_violation", NullUnless(any, b.samples_from_first_violation)}};
}

/// `b`: the subsystem's bound, whose printed T_max (SPEC §5) is echoed.
nlohmann::json SubsystemSummaryToJson(const VerifyProblem& p, const SubsystemSummary& s,
                                      const SubsystemBound& b) {
  return {{"T_max", NullUnless(p.has_bound(), b.T_max)}, {"settled", s.settled},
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
          {"best_run", NullUnless(f.best_run >= 0, f.best_run)},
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
      {"index", NullUnless(o.index >= 0, o.index)},
      {"shell", NullUnless(o.shell >= 0, o.shell)},
      {"offsets", offsets},
      {"initial",
       {{"position", Vec(s.position)},
        {"velocity", Vec(s.velocity)},
        {"attitude", Vec(s.attitude)},
        {"body_rates", Vec(s.body_rates)}}},
      {"initial_position_error", o.initial_position_error},
      {"settling_status", StatusName(o.status)},
      {"position", SubsystemOutcomeToJson(p, o.position)},
      {"attitude", SubsystemOutcomeToJson(p, o.attitude)},
      {"verdict", VerdictName(p.verdict(o.verdicts))},
      {"verdicts", VerdictsToJson(o.verdicts)},
      {"score", o.score},
      {"cause_value", NullUnless(o.status == SampleStatus::kDiverged, o.cause_value)},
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
      {"T_max", NullUnless(bound, std::max(p.bounds.position.T_max, p.bounds.attitude.T_max))},
      {"bounds", NullUnless(bound, FixedTimeBoundsToJson(p.bounds))},
      {"no_bound", NullUnless(!bound, p.no_bound)},
      {"controller_type", kControllerTypeNames[static_cast<int>(p.scenario.controller.type)]},
      {"bound", NullUnless(bound, BoundKindName(s.bound))},
      {"by_bound", NullUnless(bound, by_bound)},
      {"horizon", p.horizon},
      {"resolution", p.scenario.simulation.dt},
      {"tolerances", {{"position", p.options.settling.position}, {"attitude", p.options.settling.attitude}}},
      {"samples", s.samples},
      {"settled", s.settled},
      {"not_settled", s.not_settled},
      {"diverged", s.diverged},
      {"settling_time", StatsToJson(s.settling)},
      {"position", SubsystemSummaryToJson(p, s.position, p.bounds.position)},
      {"attitude", SubsystemSummaryToJson(p, s.attitude, p.bounds.attitude)},
      {"confidence", p.options.statistics.confidence},
      {"epsilon", p.options.statistics.epsilon},
      {"samples_needed", s.samples_needed},
      {"divergence_causes", causes},
      {"worst", s.worst >= 0 ? OutcomeToJson(p, outcomes.At(s.worst)) : nlohmann::json(nullptr)},
      {"falsification", falsification ? FalsificationToJson(p, *falsification) : nlohmann::json(nullptr)},
      {"lyapunov", lyapunov ? LyapunovReportToJson(*lyapunov) : nlohmann::json(nullptr)},
      {"options", options},
      {"scenario", ScenarioToJson(p.scenario)},
  };
  // the summary line: the counts and Clopper–Pearson limits of options.bound, as in by_bound
  const nlohmann::json& selected = by_bound.at(BoundKindName(s.bound));
  for (const char* key : {"holds", "violations", "inconclusive"}) j[key] = selected.at(key);
  for (const char* key :
       {"violation_upper_bound", "violation_upper_bound_conservative", "violation_lower_bound"}) {
    j[key] = NullUnless(bound, selected.at(key));
  }
  return j;
}

}  // namespace ftq::verify
