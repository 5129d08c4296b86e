// The empirical settling time of SPEC §6 on a sampled signal.
//
// For samples e_k = ‖e(t_k)‖, k = 0..N−1, and a tolerance δ, the settling time is the first sample
// time from which every later sample is within the tolerance:
//   k* = the last k with e_k > δ;   t_s = t_0 when there is none, t_{k*+1} otherwise;
//   not settled when k* = N − 1 (the last sample still exceeds δ).
// This is the definition the core driver applies on the fly at every RK4 step
// (Metrics::settling_time_position / _attitude), so a recording taken at record_interval = dt
// gives the same number (tests/verify/settling_test.cc holds the two together). On a coarser
// recording the time is resolved to one record interval.
#pragma once

#include <vector>

namespace ftq::verify {

struct SettlingResult {
  bool settled = false;
  double time = 0.0;  ///< t_s [s], on the time axis of the samples; meaningful when settled
};

/// `values` and `threshold` in any monotone measure of the error (the norm, or its square against
/// δ² to reproduce the core's comparison bit for bit). Empty input: not settled.
SettlingResult SettlingFromSamples(const std::vector<double>& times, const std::vector<double>& values,
                                   double threshold);

}  // namespace ftq::verify
