#include "ftq/tuning/refine.h"

#include <ceres/ceres.h>

#include <algorithm>

namespace ftq::tuning {
namespace {

/// r(u) and its central-difference Jacobian, every point of one call in one oracle call.
class BatchedDifferenceCost : public ceres::CostFunction {
 public:
  BatchedDifferenceCost(const RefineOracle& oracle, int p, int m, double step, RefineSummary& summary)
      : oracle_(oracle), p_(p), m_(m), step_(step), summary_(summary) {
    set_num_residuals(m);
    mutable_parameter_block_sizes()->push_back(p);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* u = parameters[0];
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    std::vector<std::vector<double>> points{std::vector<double>(u, u + p_)};
    std::vector<double> h_plus(p_), h_minus(p_);
    if (want_jacobian) {
      for (int k = 0; k < p_; ++k) {
        h_plus[k] = std::min(step_, 1.0 - u[k]);
        h_minus[k] = std::min(step_, u[k]);
        points.push_back(points[0]);
        points.back()[k] += h_plus[k];
        points.push_back(points[0]);
        points.back()[k] -= h_minus[k];
      }
    }
    std::vector<RefinePoint> res;
    try {
      res = oracle_(points);
    } catch (...) {
      return false;  // Ceres treats a failed evaluation as a rejected step
    }
    ++summary_.oracle_calls;
    if (want_jacobian) ++summary_.jacobians;
    const auto wrong_size = [&](const RefinePoint& r) { return static_cast<int>(r.residuals.size()) != m_; };
    if (res.size() != points.size() || std::any_of(res.begin(), res.end(), wrong_size)) return false;
    if (!res[0].ok) return false;
    std::copy(res[0].residuals.begin(), res[0].residuals.end(), residuals);
    if (want_jacobian) {
      double* J = jacobians[0];  // row-major m × p
      for (int k = 0; k < p_; ++k) {
        const std::vector<double>& plus = res[1 + 2 * k].residuals;
        const std::vector<double>& minus = res[2 + 2 * k].residuals;
        const double span = h_plus[k] + h_minus[k];
        for (int i = 0; i < m_; ++i) J[i * p_ + k] = (plus[i] - minus[i]) / span;
      }
    }
    return true;
  }

 private:
  const RefineOracle& oracle_;
  int p_, m_;
  double step_;
  RefineSummary& summary_;
};

class InterruptCallback : public ceres::IterationCallback {
 public:
  explicit InterruptCallback(const std::atomic<bool>* flag) : flag_(flag) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return flag_ != nullptr && flag_->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* flag_;
};

}  // namespace

RefineSummary Refine(const RefineOracle& oracle, const std::vector<double>& u0, int residual_count,
                     const RefineSpec& spec, const std::atomic<bool>* interrupt) {
  RefineSummary summary;
  summary.ran = true;
  summary.u = u0;
  for (double& x : summary.u) x = std::clamp(x, 0.0, 1.0);
  const int p = static_cast<int>(u0.size());

  ceres::Problem problem;
  problem.AddResidualBlock(
      new BatchedDifferenceCost(oracle, p, residual_count, spec.step, summary), nullptr,
      summary.u.data());
  for (int k = 0; k < p; ++k) {
    problem.SetParameterLowerBound(summary.u.data(), k, 0.0);
    problem.SetParameterUpperBound(summary.u.data(), k, 1.0);
  }
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = spec.max_iterations;
  options.function_tolerance = spec.function_tolerance;
  options.initial_trust_region_radius = spec.initial_trust_region_radius;
  options.max_trust_region_radius = std::max(options.max_trust_region_radius, spec.initial_trust_region_radius);
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;  // the oracle parallelises the simulations itself
  // With bounds, Ceres would line-search along the projected step, evaluating a full Jacobian
  // (2p + 1 simulated gain sets) at every candidate before knowing whether it is accepted; a
  // projected trust-region step alone costs one residual evaluation per candidate.
  options.max_num_line_search_step_size_iterations = 0;
  InterruptCallback callback(interrupt);
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  summary.termination = std::string(ceres::TerminationTypeToString(s.termination_type)) + ": " + s.message;
  summary.iterations = s.num_successful_steps + s.num_unsuccessful_steps;
  summary.ls_cost_before = s.initial_cost;
  summary.ls_cost_after = s.IsSolutionUsable() ? s.final_cost : s.initial_cost;
  if (!s.IsSolutionUsable()) summary.u = u0;
  return summary;
}

}  // namespace ftq::tuning
