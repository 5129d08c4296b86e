#include <gtest/gtest.h>
#include "ftq/simulate.h"
TEST(Smoke, PaperRuns) {
  ftq::Scenario s;
  auto r = ftq::SimulateReference(ftq::InstanceFromScenario(s), s.trajectory, s.simulation);
  std::printf("status %d t %g rms %g max %g\n", (int)r.status, r.diverged_at, r.metrics.rms_position, r.metrics.max_position);
}
