// The core metrics (ftq::Metrics, simulate.h) a study reports, by name: one list shared by the
// study reader (success bounds, worst-sample ranking), the statistics and the CSV/JSON writers.
// Names follow MetricsToJson where it has the metric.
#pragma once

#include <array>
#include <string>

#include "ftq/simulate.h"

namespace ftq::robustness {

struct MetricDef {
  const char* name;      ///< column of samples.csv and key of report.json
  const char* unit;      ///< SI unit
  double Metrics::*value;
};

inline constexpr int kMetricCount = 16;

/// Every metric of ftq::Metrics except `duration` (t_end − t_start for every completed sample).
/// Settling times of a completed sample that did not settle are t_end + dt (the step after the last
/// one above the tolerance), so "late" and "never" rank together at the top.
const std::array<MetricDef, kMetricCount>& MetricTable();

/// Index into MetricTable(), or −1 for an unknown name.
int MetricIndex(const std::string& name);

/// Comma-separated metric names, for error messages.
std::string MetricNames();

}  // namespace ftq::robustness
