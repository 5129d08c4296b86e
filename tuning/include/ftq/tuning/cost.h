// The cost of a candidate gain set over a scenario set (the formula: tuning_spec.h, CostSpec; the
// barrier for T_max > bound: TmaxConstraint), and the batched evaluation of many candidates in one
// ftq::SimulateBatch call.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ftq/fixed_time_bound.h"
#include "ftq/metric_table.h"
#include "ftq/simulate.h"
#include "ftq/tuning/parameter_space.h"
#include "ftq/tuning/scenario_set.h"
#include "ftq/tuning/tuning_spec.h"

namespace ftq::tuning {

enum class CandidateStatus {
  kOk,          ///< every instance reached t_end
  kDiverged,    ///< at least one instance diverged (its penalty is in the cost)
  kInfeasible,  ///< T_max > bound: never the best (not simulated under the barrier method)
  kError,       ///< the candidate could not be simulated (message says why); finite penalty cost
};
inline constexpr std::array<const char*, 4> kCandidateStatusNames{"ok", "diverged", "infeasible",
                                                                  "error"};

struct CandidateResult {
  CandidateStatus status = CandidateStatus::kOk;
  double cost = 0;             ///< always finite
  double t_max_s = 0;          ///< T_max of the constraint's subsystem (0 when not computable)
  int diverged = 0;            ///< instances that diverged
  double first_divergence_s = 0;  ///< earliest t_div (0 when none diverged)
  /// mean over instances (a diverged one contributes [t_0, t_div))
  std::array<double, kMetricCount> mean_metrics{};
  /// mean_missing[k]: some instance has no value of metric k (a settling time it did not reach,
  /// SPEC §6), so the mean is not a number: reports write null, the journal an empty cell.
  /// mean_metrics[k] then still holds the mean of the raw values (what a weight on it charges).
  std::array<bool, kMetricCount> mean_missing{};
  /// mean_metrics[k], or nothing when mean_missing[k].
  std::optional<double> Mean(int k) const {
    return mean_missing[k] ? std::nullopt : std::optional<double>(mean_metrics[k]);
  }
  std::vector<double> residuals;  ///< refinement residuals, when asked for
  std::string message;         ///< kError: what went wrong
  bool feasible() const { return status != CandidateStatus::kInfeasible && status != CandidateStatus::kError; }
};

/// The chosen bound (printed T_max, corrected T_max or T*) of the chosen subsystem: max of attitude
/// and position, or one of them.
double SubsystemTmax(const FixedTimeBounds& b, TmaxSubsystem s, BoundKind kind = BoundKind::kPrinted);

/// Divergence term of one instance, in (P, 2P] (CostSpec): finite, so the optimiser keeps moving.
double DivergenceCost(double penalty, double t_div, double t_start, double t_end);
/// Barrier cost of an infeasible candidate.
double InfeasibleCost(double penalty, double t_max, double bound);

class CandidateEvaluator {
 public:
  CandidateEvaluator(ScenarioSet set, CostSpec cost, TmaxConstraint constraint, int threads = 0);

  /// Scores every candidate; all instances of all simulated candidates go into ONE SimulateBatch
  /// call. With `residuals` (the refinement's sampling and weights), every candidate is simulated
  /// (infeasible ones too, still marked infeasible) and its residual vector filled. Never throws.
  std::vector<CandidateResult> Evaluate(const std::vector<CandidateGains>& candidates,
                                        const RefineSpec* residuals = nullptr);
  CandidateResult Evaluate(const CandidateGains& g) {
    return Evaluate(std::vector<CandidateGains>{g}).front();
  }

  /// T_max of the constraint's subsystem; throws std::invalid_argument for invalid gains. 0 when
  /// the set's controller has no bound (pid, se3, μ = ν = 1: NoBoundReason), which the journal
  /// writes as t_max_s = 0.
  double Tmax(const CandidateGains& g) const;
  int instances() const { return static_cast<int>(set_.instances.size()); }
  const ScenarioSet& set() const { return set_; }
  /// Residuals per candidate for a request (6 per instance and sample).
  int ResidualCount(const RefineSpec& r) const;

  long long instance_steps() const { return instance_steps_; }  ///< simulated so far
  double simulation_seconds() const { return simulation_s_; }   ///< wall time inside SimulateBatch
  long long batch_calls() const { return batch_calls_; }

 private:
  CandidateResult Score(const InstanceResult* results, const Recording* recordings,
                        const RefineSpec* residuals, double t_max) const;

  ScenarioSet set_;
  CostSpec cost_;
  std::vector<std::pair<int, double>> weights_;  ///< (metric index, weight)
  TmaxConstraint constraint_;
  int threads_;
  long long instance_steps_ = 0;
  double simulation_s_ = 0;
  long long batch_calls_ = 0;
};

}  // namespace ftq::tuning
