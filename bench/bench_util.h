// Workloads shared by the benchmark programs: the paper scenario (SPEC §3–§4, safeguard on) with
// N instances whose initial states differ, as the "workload that counts" prescribes.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdint>
#include <ctime>

#include "ftq/random.h"
#include "ftq/simulate.h"

namespace ftq::bench {

/// The paper scenario over [0, t_end_s] with `n` instances: initial position offsets up to ±0.5 m,
/// attitude up to ±0.1 rad and body rates up to ±0.2 rad/s, drawn from Rng(seed, instance index).
inline BatchProblem PaperProblem(int n, double t_end_s, std::uint64_t seed = 7) {
  const Scenario s;  // the built-in scenario is the paper's
  BatchProblem pb = ProblemFromScenario(s, /*record=*/false);
  pb.simulation.t_end = t_end_s;
  const Instance base = pb.instances[0];
  pb.instances.assign(n, base);
  for (int i = 0; i < n; ++i) {
    Rng rng(seed, static_cast<std::uint64_t>(i));
    InitialState& init = pb.instances[i].initial;
    for (int a = 0; a < 3; ++a) {
      init.position[a] = rng.Uniform(-0.5, 0.5);
      init.attitude[a] = rng.Uniform(-0.1, 0.1);
      init.body_rates[a] = rng.Uniform(-0.2, 0.2);
    }
  }
  return pb;
}

/// Instance-steps of a problem: the unit of every benchmark's items_per_second.
inline double InstanceSteps(const BatchProblem& pb) {
  return static_cast<double>(pb.instances.size()) * static_cast<double>(pb.simulation.steps());
}

/// CPU time of the whole process (every thread) [s]. With it a benchmark also reports
/// instance-steps per CPU-second, which other processes on a shared machine do not dilute
/// (bench/run prints it beside the wall-clock rates).
inline double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Times SimulateBatch(pb) on `threads` threads: items = instance-steps, and instance-steps per
/// process CPU-second as a counter.
inline void FlyBatch(benchmark::State& state, const BatchProblem& pb, int threads) {
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    BatchResult r = SimulateBatch(pb, {.threads = threads});
    benchmark::DoNotOptimize(r.instances.data());
  }
  const double items = static_cast<double>(state.iterations()) * InstanceSteps(pb);
  state.SetItemsProcessed(static_cast<int64_t>(items));
  state.counters["items_per_cpu_second"] = items / (ProcessCpuSeconds() - cpu0);
  state.counters["instances"] = static_cast<double>(pb.instances.size());
  state.counters["threads"] = threads;
}

}  // namespace ftq::bench
