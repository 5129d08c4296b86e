// Ceres refinement (optional last stage): Levenberg–Marquardt on the residual vector r(u) of
// tuning_spec.h: RefineSpec, u the unit-box coordinates of the free parameters (bounds [0, 1]).
//
// Jacobian by central differences in unit coordinates,
//   ∂r/∂u_k ≈ (r(u + h⁺ e_k) − r(u − h⁻ e_k)) / (h⁺ + h⁻),   h⁺ = min(h, 1 − u_k), h⁻ = min(h, u_k),
// (one-sided where u_k sits on a bound), with all 2p + 1 points of one Jacobian passed to the
// oracle at once so that they are simulated in one batched call.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "ftq/tuning/tuning_spec.h"

namespace ftq::tuning {

/// The oracle's answer for one unit point.
struct RefinePoint {
  bool ok = false;          ///< false: a failed evaluation (infeasible, error): Ceres rejects the step
  std::vector<double> residuals;
};
/// Evaluates many unit points at once (one batched simulation for the uncached ones).
using RefineOracle = std::function<std::vector<RefinePoint>(const std::vector<std::vector<double>>&)>;

struct RefineSummary {
  bool ran = false;
  std::string termination;     ///< Ceres' termination type and message
  int iterations = 0;
  double ls_cost_before = 0;   ///< ½‖r‖² at the start
  double ls_cost_after = 0;    ///< ½‖r‖² at the end
  int oracle_calls = 0;        ///< batched calls (residual-only and Jacobian)
  int jacobians = 0;           ///< of which Jacobian calls (2p + 1 points each)
  std::vector<double> u;       ///< the refined unit point
};

/// Refines from u0. `residual_count` is the length of every residual vector; `interrupt` (may be
/// null) aborts between iterations. Never throws for numerical outcomes.
RefineSummary Refine(const RefineOracle& oracle, const std::vector<double>& u0, int residual_count,
                     const RefineSpec& spec, const std::atomic<bool>* interrupt = nullptr);

}  // namespace ftq::tuning
