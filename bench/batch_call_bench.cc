// The batched call of the Python module, timed from C++: N copies of the built-in paper scenario
// (Section IV, Table 1, safeguard on) over [0, t_end] in one SimulateBatch call on all cores.
// bench/python_batch times ftquad.simulate_batch on the same instances beside it (interleaved
// rounds) and writes the "Python module" section of bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include "bench_util.h"
#include "ftq/scenario_io.h"

namespace {

/// Args: instances, flight length [s].
void BM_PaperBatchCall(benchmark::State& state) {
  ftq::Scenario s = ftq::DefaultScenario();
  s.simulation.t_end = static_cast<double>(state.range(1));
  ftq::BatchProblem pb = ftq::ProblemFromScenario(s, /*record=*/false);
  const ftq::Instance one = pb.instances[0];
  pb.instances.assign(static_cast<size_t>(state.range(0)), one);
  ftq::bench::FlyBatch(state, pb, /*threads=*/0);
}
BENCHMARK(BM_PaperBatchCall)->Args({4096, 50})->Args({4096, 5})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
