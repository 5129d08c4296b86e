// gain_check: uses the installed ftquad libraries from a project of its own.
// Simulates the paper scenario with Table 1 gains and with ρ11 = λ11 = 30 in one batched call
// (ftq::core), prints T_max of Lemma 4 as JSON (ftq::verify) and each run's RMS position error in
// the journal's round-trip form (ftq::tuning). Exit 0 when both runs reached t_end.
#include <iostream>

#include "ftq/scenario_io.h"
#include "ftq/simulate.h"
#include "ftq/tuning/journal.h"
#include "ftq/verify/bound_report.h"

int main() {
  ftq::Scenario table1 = ftq::DefaultScenario();
  table1.simulation.t_end = 5.0;
  ftq::Scenario stiffer = table1;
  stiffer.gains.rho11 = stiffer.gains.lambda11 = {30, 30, 30};

  ftq::BatchProblem problem = ftq::ProblemFromScenario(table1, /*record=*/false);
  problem.instances.push_back(ftq::InstanceFromScenario(stiffer));
  const ftq::BatchResult result = ftq::SimulateBatch(problem);

  std::cout << ftq::verify::FixedTimeBoundsToJson(ftq::ComputeFixedTimeBounds(table1.gains)).dump(2)
            << '\n';
  bool ok = true;
  for (std::size_t i = 0; i < result.instances.size(); ++i) {
    const ftq::InstanceResult& r = result.instances[i];
    std::cout << (i == 0 ? "table 1" : "rho11 = lambda11 = 30") << ": "
              << (r.diverged() ? "diverged" : "ok") << ", rms position error "
              << ftq::tuning::RoundTrip(r.metrics.rms_position) << " m\n";
    ok = ok && !r.diverged();
  }
  return ok ? 0 : 1;
}
