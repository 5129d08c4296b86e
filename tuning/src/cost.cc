#include "ftq/tuning/cost.h"

#include "ftq/closed_loop.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace ftq::tuning {
namespace {

/// Cost of a candidate that could not be simulated at all (invalid gains, simulator error): above
/// every diverged cost (≤ 2P), so the optimiser moves away, and finite.
constexpr double kErrorPenaltyFactor = 4.0;

void MarkError(CandidateResult& c, double penalty, std::string message) {
  c.status = CandidateStatus::kError;
  c.cost = kErrorPenaltyFactor * penalty;
  c.message = std::move(message);
}

}  // namespace

double SubsystemTmax(const FixedTimeBounds& b, TmaxSubsystem s, BoundKind kind) {
  switch (s) {
    case TmaxSubsystem::kAttitude: return b.attitude.Time(kind);
    case TmaxSubsystem::kPosition: return b.position.Time(kind);
    case TmaxSubsystem::kMax: break;
  }
  return std::max(b.attitude.Time(kind), b.position.Time(kind));
}

double DivergenceCost(double penalty, double t_div, double t_start, double t_end) {
  const double reached = std::clamp((t_div - t_start) / (t_end - t_start), 0.0, 1.0);
  return penalty * (2.0 - reached);
}

double InfeasibleCost(double penalty, double t_max, double bound) {
  // T_max can be enormous (ν → 1); the log keeps the barrier finite and graded.
  return 2.0 * penalty * (1.0 + std::log(std::max(t_max / bound, 1.0)));
}

CandidateEvaluator::CandidateEvaluator(ScenarioSet set, CostSpec cost, TmaxConstraint constraint,
                                       int threads)
    : set_(std::move(set)), cost_(std::move(cost)), constraint_(constraint), threads_(threads) {
  for (const auto& [name, w] : cost_.weights) {
    const int k = MetricIndex(name);
    if (k < 0) throw std::invalid_argument("cost.weights: unknown metric '" + name + "'");
    if (w != 0.0) weights_.emplace_back(k, w);
  }
}

double CandidateEvaluator::Tmax(const CandidateGains& g) const {
  const ControllerType type = set_.instances.empty() ? ControllerType::kFtbnn
                                                     : set_.instances[0].controller.type;
  if (!NoBoundReason(type, g.gains).empty()) return 0.0;
  return SubsystemTmax(ComputeFixedTimeBounds(g.gains, constraint_.eta), constraint_.subsystem,
                       constraint_.bound);
}

int CandidateEvaluator::ResidualCount(const RefineSpec& r) const {
  SimOptions sim = set_.simulation;
  sim.record_interval = r.sample_interval_s;
  const long long rows = sim.steps() / sim.record_every() + 1;
  return static_cast<int>(6 * rows * static_cast<long long>(set_.instances.size()));
}

CandidateResult CandidateEvaluator::Score(const InstanceResult* results, const Recording* recordings,
                                          const RefineSpec* residuals, double t_max) const {
  CandidateResult c;
  c.t_max_s = t_max;
  const int n = instances();
  const SimOptions& sim = set_.simulation;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const InstanceResult& r = results[i];
    for (int k = 0; k < kMetricCount; ++k) {
      c.mean_metrics[k] += r.metrics.*MetricTable()[k].value / n;
      if (!MetricValue(r.metrics, k)) c.mean_missing[k] = true;
    }
    if (r.diverged()) {
      if (c.diverged == 0 || r.diverged_at < c.first_divergence_s) c.first_divergence_s = r.diverged_at;
      ++c.diverged;
      sum += DivergenceCost(cost_.divergence_penalty, r.diverged_at, sim.t_start, sim.t_end);
    } else {
      double j = 0;
      for (const auto& [k, w] : weights_) j += w * (r.metrics.*MetricTable()[k].value);
      sum += j;
    }
  }
  c.cost = sum / n;
  c.status = c.diverged > 0 ? CandidateStatus::kDiverged : CandidateStatus::kOk;
  if (!std::isfinite(c.cost)) MarkError(c, cost_.divergence_penalty, "non-finite cost from the metrics");
  if (residuals != nullptr) {
    SimOptions rs = sim;
    rs.record_interval = residuals->sample_interval_s;
    const long long rows = rs.steps() / rs.record_every() + 1;
    const double sp = std::sqrt(residuals->position_weight * residuals->sample_interval_s / n);
    const double sa = std::sqrt(residuals->attitude_weight * residuals->sample_interval_s / n);
    c.residuals.reserve(6 * rows * n);
    for (int i = 0; i < n; ++i) {
      const std::vector<RecordRow>& rec = recordings[i].rows;
      for (long long k = 0; k < rows; ++k) {
        if (k < static_cast<long long>(rec.size())) {
          const RecordRow& row = rec[k];
          for (int a = 0; a < 3; ++a) c.residuals.push_back(sp * (row[1 + a] - row[13 + a]));
          for (int a = 0; a < 3; ++a) {
            const double e = row[7 + a] - row[16 + a];
            c.residuals.push_back(sa * (a == 2 ? WrapAngle(e) : e));
          }
        } else {
          // after a divergence: the largest errors the run could have shown
          for (int a = 0; a < 3; ++a) c.residuals.push_back(sp * sim.max_position_error);
          for (int a = 0; a < 3; ++a) c.residuals.push_back(sa * M_PI);
        }
      }
    }
  }
  return c;
}

std::vector<CandidateResult> CandidateEvaluator::Evaluate(const std::vector<CandidateGains>& candidates,
                                                          const RefineSpec* residuals) {
  std::vector<CandidateResult> out(candidates.size());
  std::vector<int> to_simulate;
  std::vector<bool> infeasible(candidates.size(), false);
  for (size_t c = 0; c < candidates.size(); ++c) {
    try {
      candidates[c].Validate();
      out[c].t_max_s = Tmax(candidates[c]);
    } catch (const std::exception& e) {
      MarkError(out[c], cost_.divergence_penalty, e.what());
      continue;
    }
    infeasible[c] = constraint_.bound_s && out[c].t_max_s > *constraint_.bound_s;
    if (infeasible[c] && constraint_.method == ConstraintMethod::kBarrier && residuals == nullptr) {
      out[c].status = CandidateStatus::kInfeasible;
      out[c].cost = InfeasibleCost(cost_.divergence_penalty, out[c].t_max_s, *constraint_.bound_s);
      continue;
    }
    to_simulate.push_back(static_cast<int>(c));
  }
  if (to_simulate.empty()) return out;

  const int n = instances();
  BatchProblem pb;
  pb.simulation = set_.simulation;
  if (residuals != nullptr) pb.simulation.record_interval = residuals->sample_interval_s;
  pb.trajectories = set_.trajectories;
  pb.instances.reserve(to_simulate.size() * n);
  for (int c : to_simulate) {
    for (const Instance& in : set_.instances) {
      pb.instances.push_back(in);
      candidates[c].ApplyTo(pb.instances.back());
    }
  }
  if (residuals != nullptr) {
    for (int i = 0; i < static_cast<int>(pb.instances.size()); ++i) pb.record.push_back(i);
  }
  BatchResult res;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    BatchOptions options;
    options.threads = threads_;
    res = SimulateBatch(pb, options);
    simulation_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++batch_calls_;
  } catch (const std::exception& e) {
    for (int c : to_simulate) MarkError(out[c], cost_.divergence_penalty, e.what());
    return out;
  }
  const long long steps = pb.simulation.steps();
  for (size_t s = 0; s < to_simulate.size(); ++s) {
    const int c = to_simulate[s];
    const InstanceResult* r = res.instances.data() + s * n;
    for (int i = 0; i < n; ++i) {
      instance_steps_ += r[i].diverged()
                             ? std::llround((r[i].diverged_at - pb.simulation.t_start) / pb.simulation.dt)
                             : steps;
    }
    out[c] = Score(r, residuals ? res.recordings.data() + s * n : nullptr, residuals, out[c].t_max_s);
    if (infeasible[c]) {
      out[c].status = CandidateStatus::kInfeasible;
      if (constraint_.method == ConstraintMethod::kBarrier) {
        out[c].cost = InfeasibleCost(cost_.divergence_penalty, out[c].t_max_s, *constraint_.bound_s);
      }
    }
  }
  return out;
}

}  // namespace ftq::tuning
