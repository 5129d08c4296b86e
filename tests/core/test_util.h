// Helpers shared by the core tests.
#pragma once

#include <array>
#include <algorithm>
#include <cmath>
#include <string>

#include "ftq/closed_loop.h"
#include "ftq/metric_table.h"
#include "ftq/rk4.h"
#include "ftq/simulate.h"

namespace ftq::test {

using State = std::array<double, kStateSize>;

/// Kernel parameters of a plant with Table 1 gains and default options.
inline KernelParams<double> PlantKernel(const PlantParams& p) {
  return MakeKernelParams(p, Gains{}, ControllerOptions{}, p);
}

/// Integrates the plant alone (states 0..12) under constant controls u with core's RK4 step —
/// for closed-form checks of the truth model without the controller.
inline State IntegratePlant(const KernelParams<double>& k, State x, const double u[4], double t_end,
                            double dt) {
  const long long n = std::llround(t_end / dt);
  const auto plant = [&](double, const double* s, double* d) {
    double applied[4];
    EvaluatePlant(k, s, AttitudeTrig<double>(s + kAtt), u, d, applied);  // writes d[0..12)
  };
  State k1{}, k_stage{}, ksum{}, next = x;
  for (long long i = 0; i < n; ++i) {
    plant(0.0, x.data(), k1.data());
    Rk4Step<12>(plant, 0.0, dt, dt, x.data(), k1.data(), next.data(), k_stage.data(), ksum.data());
    std::copy(next.begin(), next.begin() + 12, x.begin());
  }
  return x;
}

/// Relative difference with a floor `scale` for values near zero.
inline double RelDiff(double a, double b, double scale = 1.0) {
  return std::fabs(a - b) / std::max({std::fabs(a), std::fabs(b), scale});
}

/// Largest relative difference over the accumulated metrics of core's MetricTable (floor 1e-9 for
/// metrics near zero). Settling times are left out: they are step-quantised, and a one-step shift
/// is not a numerical difference of the kind these comparisons bound.
inline double WorstMetricDiff(const Metrics& a, const Metrics& b) {
  double worst = 0;
  for (const MetricDef& m : MetricTable()) {
    if (std::string(m.name).rfind("settling_", 0) == 0) continue;
    worst = std::max(worst, RelDiff(a.*m.value, b.*m.value, 1e-9));
  }
  return worst;
}

}  // namespace ftq::test
