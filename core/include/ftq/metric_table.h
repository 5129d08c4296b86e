// The metrics of ftq::Metrics (simulate.h) by name: one list for every report, cost and study.
// Names are the keys of MetricsToJson and the columns of CSV outputs.
#pragma once

#include <array>
#include <optional>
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

/// MetricTable()[k] of m, or nothing for a settling time the run did not reach (SPEC §6: a run
/// that did not settle, or diverged, has no settling time; outputs write null or an empty cell,
/// never the step after the last sample above the tolerance).
std::optional<double> MetricValue(const Metrics& m, int k);

/// Index into MetricTable(), or −1 for an unknown name.
int MetricIndex(const std::string& name);

}  // namespace ftq
