#include "ftq/metric_table.h"

namespace ftq {

const std::array<MetricDef, kMetricCount>& MetricTable() {
  static const std::array<MetricDef, kMetricCount> table{{
      {"rms_position_error", "m", &Metrics::rms_position},
      {"max_position_error", "m", &Metrics::max_position},
      {"ise_position", "m^2 s", &Metrics::ise_position},
      {"iae_position", "m s", &Metrics::iae_position},
      {"itae_position", "m s^2", &Metrics::itae_position},
      {"rms_attitude_error", "rad", &Metrics::rms_attitude},
      {"max_attitude_error", "rad", &Metrics::max_attitude},
      {"ise_attitude", "rad^2 s", &Metrics::ise_attitude},
      {"iae_attitude", "rad s", &Metrics::iae_attitude},
      {"itae_attitude", "rad s^2", &Metrics::itae_attitude},
      {"control_effort_thrust", "N^2 s", &Metrics::control_effort_thrust},
      {"control_effort_torque", "N^2 m^2 s", &Metrics::control_effort_torque},
      {"max_thrust", "N", &Metrics::max_thrust},
      {"max_tilt", "rad", &Metrics::max_tilt},
      {"settling_time_position", "s", &Metrics::settling_time_position},
      {"settling_time_attitude", "s", &Metrics::settling_time_attitude},
  }};
  return table;
}

std::optional<double> MetricValue(const Metrics& m, int k) {
  const MetricDef& d = MetricTable()[k];
  if (d.value == &Metrics::settling_time_position && !m.position_settled) return std::nullopt;
  if (d.value == &Metrics::settling_time_attitude && !m.attitude_settled) return std::nullopt;
  return m.*d.value;
}

int MetricIndex(const std::string& name) {
  const auto& t = MetricTable();
  for (int i = 0; i < kMetricCount; ++i) {
    if (name == t[i].name) return i;
  }
  return -1;
}

}  // namespace ftq
