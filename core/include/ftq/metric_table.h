// The metrics of ftq::Metrics (simulate.h) by name: one list for every report, cost and study.
// Names are the keys of MetricsToJson and the columns of CSV outputs.
#pragma once

#include <array>
#include <string>

#include "ftq/simulate.h"

namespace ftq {

struct MetricDef {
  const char* name;       ///< report key / CSV column
  const char* unit;       ///< SI unit
  double Metrics::*value;
};

inline constexpr int kMetricCount = 16;

/// Every double of Metrics but `duration`. Settling times are absolute times; for a run that did
/// not settle they are the step after the last sample above the tolerance (see Metrics).
const std::array<MetricDef, kMetricCount>& MetricTable();

/// Index into MetricTable(), or −1 for an unknown name.
int MetricIndex(const std::string& name);

/// Comma-separated metric names, for error messages.
std::string MetricNames();

}  // namespace ftq
