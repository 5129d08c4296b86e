// The workloads the project runs, as plain SimulateBatch calls of the same shape (the verify
// library builds exactly such batches; it is not linked here so that the benchmark measures the
// simulator alone; bench/frontend_bench.cc runs the front ends themselves, tuning included):
//   BM_PaperFlight        the workload that counts: the paper scenario, N = 4096 distinct
//                         initial states, dt = 1 ms, metrics on, no recording. Per iteration the
//                         first 5 s (20.5 M instance-steps); BM_PaperFlightFull runs the whole
//                         50-s flight once (204.8 M instance-steps).
//   BM_PaperFlight/pid, BM_PaperFlight/se3   the same with the baseline controllers (SPEC §7).
//   BM_VerifySampleBatch  one chunk of Monte-Carlo verification: 1024 regulation samples (hover
//                         set-point, random initial position, velocity and attitude errors), 2 s.
// Items are instance-steps; real time (TBB workers do the work).
#include <benchmark/benchmark.h>

#include <string>

#include "bench_util.h"

namespace ftq::bench {
namespace {

void Fly(benchmark::State& state, const BatchProblem& pb) {
  FlyBatch(state, pb, static_cast<int>(state.range(0)));
}

void BM_PaperFlight(benchmark::State& state) { Fly(state, PaperProblem(4096, 5.0)); }
BENCHMARK(BM_PaperFlight)->ArgName("threads")->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()
    ->Unit(benchmark::kSecond);

void BM_PaperFlightFull(benchmark::State& state) { Fly(state, PaperProblem(4096, 50.0)); }
BENCHMARK(BM_PaperFlightFull)->ArgName("threads")->Arg(2)->Iterations(1)->UseRealTime()
    ->Unit(benchmark::kSecond);

/// The same workload flown by each controller type of SPEC §7 (one law per block): the FTBNN row
/// is BM_PaperFlight itself; the baselines' rows give their cost per simulated step beside it.
BatchProblem Typed(BatchProblem pb, ControllerType type) {
  for (Instance& in : pb.instances) in.controller.type = type;
  return pb;
}
void BM_PaperFlightPid(benchmark::State& state) {
  Fly(state, Typed(PaperProblem(4096, 5.0), ControllerType::kPid));
}
void BM_PaperFlightSe3(benchmark::State& state) {
  Fly(state, Typed(PaperProblem(4096, 5.0), ControllerType::kSe3));
}
BENCHMARK(BM_PaperFlightPid)->Name("BM_PaperFlight/pid")->ArgName("threads")->Arg(1)->Arg(2)
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_PaperFlightSe3)->Name("BM_PaperFlight/se3")->ArgName("threads")->Arg(1)->Arg(2)
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

BatchProblem VerifyProblem() {
  BatchProblem pb = PaperProblem(1024, 2.0);
  TrajectorySpec hover;
  hover.type = TrajectoryType::kSetpoint;
  hover.position = {0.0, 0.0, 1.0};
  pb.trajectories = {hover};
  for (int i = 0; i < 1024; ++i) {
    Rng rng(11, static_cast<std::uint64_t>(i));
    for (int a = 0; a < 3; ++a) pb.instances[i].initial.velocity[a] = rng.Uniform(-0.5, 0.5);
  }
  return pb;
}
void BM_VerifySampleBatch(benchmark::State& state) { Fly(state, VerifyProblem()); }
BENCHMARK(BM_VerifySampleBatch)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ftq::bench

int main(int argc, char** argv) {
  // the memory claim of the issue, reported next to the numbers (BatchBytesPerInstance)
  benchmark::AddCustomContext("bytes_per_instance", std::to_string(ftq::BatchBytesPerInstance()));
  benchmark::AddCustomContext("bytes_per_instance_with_disturbances",
                              std::to_string(ftq::BatchBytesPerInstance(true)));
  benchmark::AddCustomContext("lanes_per_block", std::to_string(ftq::kLanes));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
