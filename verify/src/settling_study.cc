#include "ftq/verify/settling_study.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftq/trajectory.h"

namespace ftq::verify {
namespace {

Verdict SubsystemVerdict(const InstanceResult& r, bool settled, double t_s, double t_max,
                         double horizon, bool diverged_is_violation) {
  if (r.diverged()) return diverged_is_violation ? Verdict::kViolation : Verdict::kInconclusive;
  if (settled) return t_s > t_max ? Verdict::kViolation : Verdict::kHolds;
  return horizon >= t_max ? Verdict::kViolation : Verdict::kInconclusive;
}

Verdict Combine(Verdict a, Verdict b) {
  if (a == Verdict::kViolation || b == Verdict::kViolation) return Verdict::kViolation;
  if (a == Verdict::kInconclusive || b == Verdict::kInconclusive) return Verdict::kInconclusive;
  return Verdict::kHolds;
}

}  // namespace

const char* StatusName(SampleStatus s) {
  switch (s) {
    case SampleStatus::kSettled: return "settled";
    case SampleStatus::kNotSettled: return "not_settled";
    case SampleStatus::kDiverged: return "diverged";
  }
  return "unknown";
}

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kHolds: return "holds";
    case Verdict::kViolation: return "violation";
    case Verdict::kInconclusive: return "inconclusive";
    case Verdict::kNoBound: return "no_bound";
  }
  return "unknown";
}

VerifyProblem VerifyProblem::Make(const Scenario& scenario, const VerifyOptions& options) {
  scenario.Validate();
  options.Validate();
  VerifyProblem p;
  p.scenario = scenario;
  p.options = options;
  p.no_bound = NoBoundReason(scenario.controller.type, scenario.gains);
  if (p.has_bound()) p.bounds = ComputeFixedTimeBounds(scenario.gains, options.eta);
  p.horizon = scenario.simulation.t_end - scenario.simulation.t_start;
  // A sample must start inside the simulator's attitude domain (otherwise it "diverges" at t_start).
  const double limit = scenario.simulation.divergence_angle_deg * M_PI / 180.0;
  const OffsetVector h = options.sampling.HalfWidths();
  for (int i = 0; i < 2; ++i) {
    const double worst = std::fabs(scenario.initial.attitude[i]) + h[6 + i];
    if (!(worst < limit)) {
      std::ostringstream m;
      m << "sampling.attitude = " << h[6 + i] << " (component " << i << ") lets |initial "
        << (i == 0 ? "roll" : "pitch") << "| reach " << worst * 180.0 / M_PI
        << " deg, violating < simulation.divergence_angle_deg = "
        << scenario.simulation.divergence_angle_deg;
      throw FieldError("sampling.attitude", m.str());
    }
  }
  p.model.nominal = scenario;
  p.model.seed = static_cast<std::uint64_t>(options.seed);
  p.model.initial = options.sampling;
  p.model.settling = options.settling;
  p.model.chunk = options.chunk;
  return p;
}

BatchProblem MakeBatch(const VerifyProblem& p, const std::vector<OffsetVector>& offsets,
                       const std::vector<std::uint64_t>& streams) {
  if (streams.size() != offsets.size()) {
    throw std::invalid_argument("MakeBatch: " + std::to_string(offsets.size()) + " offsets but " +
                                std::to_string(streams.size()) + " streams");
  }
  std::vector<SampleDraw> draws(offsets.size());
  for (size_t i = 0; i < offsets.size(); ++i) {
    draws[i].index = streams[i];
    draws[i].offsets = offsets[i];
  }
  return SampleBatch(p.model, draws);
}

SampleOutcome Classify(const VerifyProblem& p, const InstanceResult& r, const OffsetVector& offsets,
                       long long index, std::uint64_t stream) {
  const SimOptions& sim = p.scenario.simulation;
  const StatisticsOptions& st = p.options.statistics;
  SampleOutcome o;
  o.index = index;
  o.shell = index >= 0 ? ShellOf(p.options.sampling, static_cast<std::uint64_t>(index)) : -1;
  o.offsets = offsets;
  o.stream = stream;
  const Desired d0 = EvaluateTrajectory(p.scenario.trajectory, sim.t_start);
  double e2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double e = p.scenario.initial.position[i] + offsets[i] - d0.p[i];
    e2 += e * e;
  }
  o.initial_position_error = std::sqrt(e2);

  const Metrics& m = r.metrics;
  o.metrics = m;
  const double dwell = p.options.settling.min_dwell;
  o.position.settled = !r.diverged() && m.position_settled && sim.t_end - m.settling_time_position >= dwell;
  o.attitude.settled = !r.diverged() && m.attitude_settled && sim.t_end - m.settling_time_attitude >= dwell;
  o.position.settling_time = o.position.settled ? m.settling_time_position - sim.t_start : 0.0;
  o.attitude.settling_time = o.attitude.settled ? m.settling_time_attitude - sim.t_start : 0.0;
  if (p.has_bound()) {
    for (BoundKind b : kBoundKinds) {
      const auto k = static_cast<size_t>(b);
      o.position.verdicts[k] = SubsystemVerdict(r, o.position.settled, o.position.settling_time,
                                                p.bounds.position.Time(b), p.horizon, st.diverged_is_violation);
      o.attitude.verdicts[k] = SubsystemVerdict(r, o.attitude.settled, o.attitude.settling_time,
                                                p.bounds.attitude.Time(b), p.horizon, st.diverged_is_violation);
      o.verdicts[k] = Combine(o.position.verdicts[k], o.attitude.verdicts[k]);
    }
  } else {  // pid, se3, μ = ν = 1 (SPEC §7): nothing to hold the settling times against
    o.position.verdicts.fill(Verdict::kNoBound);
    o.attitude.verdicts.fill(Verdict::kNoBound);
    o.verdicts.fill(Verdict::kNoBound);
  }
  if (r.diverged()) {
    o.status = SampleStatus::kDiverged;
    o.diverged_at = r.diverged_at;
    o.cause = r.cause;
    o.cause_value = r.cause_value;
    o.score = p.horizon + 3.0 + (sim.t_end - r.diverged_at) / p.horizon;
  } else if (o.position.settled && o.attitude.settled) {
    o.status = SampleStatus::kSettled;
    // Each settling time against its own subsystem's bound, in seconds of the tighter one: the
    // falsifier climbs toward a violation of the selected bound, and with equal bounds this is
    // max(t_s,pos, t_s,att) whatever the bound. ≤ h since T_min/T_s ≤ 1.
    // Without a bound (SPEC §7) the score is max(t_s,pos, t_s,att).
    const double tp = p.has_bound() ? p.bounds.position.Time(p.options.bound) : 1.0;
    const double ta = p.has_bound() ? p.bounds.attitude.Time(p.options.bound) : 1.0;
    const double t_min = std::min(tp, ta);
    o.score = std::max(o.position.settling_time * (t_min / tp), o.attitude.settling_time * (t_min / ta));
  } else {
    o.status = SampleStatus::kNotSettled;
    // Graded inside its band by how far the run strayed, so that the falsifier climbs toward
    // divergence instead of facing a plateau: kBand · max‖ξ1‖ / max_position_error < 1.
    constexpr double kBand = 0.999;
    const double strayed = std::min(1.0, m.max_position / sim.max_position_error);
    o.score = p.horizon + (o.position.settled ? 0.0 : 1.0) + (o.attitude.settled ? 0.0 : 1.0) +
              kBand * strayed;
  }
  return o;
}

std::vector<SampleOutcome> EvaluateOffsets(const VerifyProblem& p, const std::vector<OffsetVector>& offsets,
                                           const std::vector<std::uint64_t>& streams, int threads) {
  const BatchResult res = SimulateBatch(MakeBatch(p, offsets, streams), BatchOptions{threads});
  std::vector<SampleOutcome> out;
  out.reserve(offsets.size());
  for (size_t i = 0; i < offsets.size(); ++i) {
    out.push_back(Classify(p, res.instances[i], offsets[i], -1 - static_cast<long long>(i), streams[i]));
  }
  return out;
}

std::vector<SampleOutcome> RunSettlingStudy(const VerifyProblem& p, const ProgressFn& progress) {
  return RunSettlingStudyRange(p, 0, p.options.samples, progress);
}

std::vector<SampleOutcome> RunSettlingStudyRange(const VerifyProblem& p, long long begin, long long end,
                                              const ProgressFn& progress) {
  std::vector<SampleOutcome> out;
  out.reserve(static_cast<size_t>(std::max(0LL, end - begin)));
  StreamSettlingStudy(p, begin, end, [&](const SampleOutcome& o) { out.push_back(o); }, progress);
  return out;
}

void StreamSettlingStudy(const VerifyProblem& p, long long begin, long long end,
                      const std::function<void(const SampleOutcome&)>& sink, const ProgressFn& progress) {
  EngineOptions engine;
  engine.threads = p.options.threads;
  if (progress) {
    progress(0, end - begin);
    engine.progress = [&](long long done) { progress(done, end - begin); };
  }
  RunMonteCarlo(p.model, begin, end, engine, [&](const SampleDraw& d, const InstanceResult& r) {
    sink(Classify(p, r, d.offsets, static_cast<long long>(d.index), d.index));
  });
}

namespace {

/// Counts one sample into `s`: its status, and for each bound its verdicts, with the first
/// violation by initial position error (strict: of equal errors the lowest index) and by shell.
void CountSample(long long i, const SampleOutcome& o, VerifySummary& s) {
  switch (o.status) {
    case SampleStatus::kSettled: ++s.settled; break;
    case SampleStatus::kNotSettled: ++s.not_settled; break;
    case SampleStatus::kDiverged:
      ++s.diverged;
      ++s.divergence_causes[CauseName(o.cause)];
      break;
  }
  for (BoundKind kind : kBoundKinds) {
    const auto k = static_cast<size_t>(kind);
    BoundSummary& b = s.by_bound[k];
    switch (o.verdicts[k]) {
      case Verdict::kHolds: ++b.holds; break;
      case Verdict::kViolation: ++b.violations; break;
      case Verdict::kInconclusive: ++b.inconclusive; break;
      case Verdict::kNoBound: break;
    }
    if (o.position.verdicts[k] == Verdict::kViolation) ++b.position_violations;
    if (o.attitude.verdicts[k] == Verdict::kViolation) ++b.attitude_violations;
    if (o.verdicts[k] == Verdict::kViolation) {
      if (!b.first_violation_initial_error || o.initial_position_error < *b.first_violation_initial_error) {
        b.first_violation_initial_error = o.initial_position_error;
        b.first_violation = i;
      }
      if (o.shell >= 0 && (b.first_violation_shell < 0 || o.shell < b.first_violation_shell)) {
        b.first_violation_shell = o.shell;
      }
    }
  }
  const std::pair<const SubsystemOutcome*, SubsystemSummary*> subs[] = {{&o.position, &s.position},
                                                                         {&o.attitude, &s.attitude}};
  for (const auto& [so, ss] : subs) {
    if (so->settled) ++ss->settled;
    if (!so->settled && o.status != SampleStatus::kDiverged) ++ss->not_settled;
    const Verdict v = so->verdicts[static_cast<size_t>(s.bound)];
    if (v == Verdict::kViolation) ++ss->violations;
    if (v == Verdict::kInconclusive) ++ss->inconclusive;
  }
}

/// The bound's times and the Clopper–Pearson limits of its violation probability (over the
/// conclusive samples; conservative: inconclusive counted as violations), and the samples at or
/// beyond the initial error of its first violation (a second pass over the stream).
void FinishBound(const VerifyProblem& p, const OutcomeStore& outcomes, BoundKind kind,
                 const VerifySummary& s, BoundSummary& b) {
  const double c = p.options.statistics.confidence;
  b.position_s = p.bounds.position.Time(kind);
  b.attitude_s = p.bounds.attitude.Time(kind);
  b.violation_upper_bound = ClopperPearsonUpper(b.violations, s.samples - b.inconclusive, c);
  b.violation_lower_bound = ClopperPearsonLower(b.violations, s.samples - b.inconclusive, c);
  b.violation_upper_bound_conservative = ClopperPearsonUpper(b.violations + b.inconclusive, s.samples, c);
  if (b.first_violation_initial_error) {
    outcomes.ForEach([&](long long, const SampleOutcome& o) {
      if (o.initial_position_error >= *b.first_violation_initial_error) ++b.samples_from_first_violation;
    });
  }
}

}  // namespace

VerifySummary Summarize(const VerifyProblem& p, const OutcomeStore& outcomes) {
  VerifySummary s;
  s.bound = p.options.bound;
  s.samples = outcomes.size();
  std::vector<double> both, pos, att;
  double worst_score = -1.0;
  outcomes.ForEach([&](long long i, const SampleOutcome& o) {
    CountSample(i, o, s);
    if (o.position.settled) pos.push_back(o.position.settling_time);
    if (o.attitude.settled) att.push_back(o.attitude.settling_time);
    if (o.status == SampleStatus::kSettled) both.push_back(o.score);
    if (o.score > worst_score) {  // strict: the first of equal scores (lowest index) is the worst
      worst_score = o.score;
      s.worst = i;
    }
  });
  s.settling = Describe(std::move(both));
  s.position.settling = Describe(std::move(pos));
  s.attitude.settling = Describe(std::move(att));
  for (BoundKind kind : kBoundKinds) FinishBound(p, outcomes, kind, s, s.by_bound[static_cast<size_t>(kind)]);
  s.samples_needed = SamplesForZeroViolations(p.options.statistics.epsilon, p.options.statistics.confidence);
  return s;
}

}  // namespace ftq::verify
