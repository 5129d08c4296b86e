// What a user waits for (issue 13): the front ends around SimulateBatch, each through its library
// exactly as the ftquad commands call it, on the shipped input files, beside the kernel measured in
// the same program run (bench/run computes every front end's share of the kernel rate from it).
//   BM_Kernel             SimulateBatch alone: the paper flight, 1024 distinct initial states,
//                         the first 2 s.
//   BM_TuningEvaluation   CandidateEvaluator::Evaluate on experiments/tuning/paper.tuning.yaml's
//                         scenario set (16 plants, the paper flight, first 10 s of its 50 s), one
//                         candidate (what a local stage asks for) or 8 (what a DIRECT stage
//                         simulates per call, tuner.cc).
//   BM_MonteCarloBatch    robustness::RunSamples + Summarize + ReportJson of 512 samples of
//                         experiments/robustness/paper_uncertainty.yaml (first 5 s of the flight):
//                         `noisy` as shipped (gusts, random torque, sensor noise), `quiet` with
//                         its disturbances removed.
//   BM_VerifyBatch        verify::RunSettlingStudy + Summarize of 2048 samples of
//                         experiments/verify/regulation_table1.yaml with box.yaml's sampling (the
//                         first 2 s of the 20-s horizon).
// Items are instance-steps; real time (TBB workers do the work); items_per_cpu_second counts the
// CPU time of every thread of the process, the stable figure on a shared machine.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench_util.h"
#include "ftq/scenario_io.h"
#include "ftq/tuning/cost.h"
#include "ftq/tuning/scenario_set.h"
#include "ftq/tuning/tuning_spec.h"
#include "ftq/verify/settling_study.h"
#include "ftq/verify/robustness_study.h"
#include "ftq/verify/sampler.h"
#include "ftq/verify/study.h"
#include "ftq/verify/verify_options.h"

namespace ftq::bench {
namespace {

const std::string kRoot = FTQ_SOURCE_DIR;

/// Runs `body` (returning the instance-steps it simulated) per iteration; items and CPU rate as
/// FlyBatch reports them.
template <class F>
void Measure(benchmark::State& state, F&& body) {
  const double cpu0 = ProcessCpuSeconds();
  double items = 0;
  for (auto _ : state) items += body();
  state.SetItemsProcessed(static_cast<int64_t>(items));
  state.counters["items_per_cpu_second"] = items / (ProcessCpuSeconds() - cpu0);
  state.counters["threads"] = static_cast<double>(state.range(0));
}

void BM_Kernel(benchmark::State& state) {
  FlyBatch(state, PaperProblem(1024, 2.0), static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Kernel)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_TuningEvaluation(benchmark::State& state) {
  const int candidates = static_cast<int>(state.range(1));
  const tuning::TuningSpec spec = tuning::LoadTuning(kRoot + "/experiments/tuning/paper.tuning.yaml");
  const Scenario base;  // the shipped run tunes the built-in paper scenario
  tuning::ScenarioSet set = tuning::BuildScenarioSet(base, spec.scenario_set);
  set.simulation.t_end = 10.0;
  const int n = static_cast<int>(set.instances.size());
  tuning::CandidateEvaluator evaluator(set, spec.cost, spec.constraint,
                                       static_cast<int>(state.range(0)));
  std::vector<tuning::CandidateGains> gains(candidates, base.gains);
  for (int c = 0; c < candidates; ++c) gains[c].gains.rho11[0] *= 1.0 + 0.01 * c;  // distinct points
  Measure(state, [&] {
    benchmark::DoNotOptimize(evaluator.Evaluate(gains).data());
    return static_cast<double>(candidates) * n * static_cast<double>(set.simulation.steps());
  });
  state.counters["instances"] = static_cast<double>(candidates * n);
}
BENCHMARK(BM_TuningEvaluation)->ArgNames({"threads", "candidates"})
    ->ArgsProduct({{1, 2}, {1, 8}})->UseRealTime()->Unit(benchmark::kMillisecond);

template <bool kNoisy>
void BM_MonteCarloBatch(benchmark::State& state) {
  Scenario nominal = LoadScenario(kRoot + "/experiments/scenarios/paper.yaml");
  nominal.simulation.t_end = 5.0;
  robustness::Study study =
      robustness::LoadStudy(kRoot + "/experiments/robustness/paper_uncertainty.yaml", nominal);
  if (!kNoisy) study.disturbances = DisturbanceParams{};
  const robustness::Sampler sampler(nominal, study);
  constexpr long long kSamples = 512;
  robustness::RunOptions options;
  options.threads = static_cast<int>(state.range(0));
  Measure(state, [&] {
    const std::vector<InstanceResult> results = robustness::RunSamples(sampler, 0, kSamples, options);
    const VectorRecords<InstanceResult> r(results);
    const robustness::Summary summary = robustness::Summarize(sampler, r);
    benchmark::DoNotOptimize(robustness::ReportJson(sampler, r, summary, "").size());
    return static_cast<double>(kSamples) * static_cast<double>(nominal.simulation.steps());
  });
  state.counters["instances"] = static_cast<double>(kSamples);
}
BENCHMARK(BM_MonteCarloBatch<true>)->Name("BM_MonteCarloBatch/noisy")->ArgName("threads")
    ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonteCarloBatch<false>)->Name("BM_MonteCarloBatch/quiet")->ArgName("threads")
    ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_VerifyBatch(benchmark::State& state) {
  Scenario s = LoadScenario(kRoot + "/experiments/verify/regulation_table1.yaml");
  s.simulation.t_end = 2.0;
  verify::VerifyOptions o = verify::LoadVerifyOptions(kRoot + "/experiments/verify/box.yaml");
  o.samples = 2048;
  o.threads = static_cast<int>(state.range(0));
  const verify::VerifyProblem p = verify::VerifyProblem::Make(s, o);
  Measure(state, [&] {
    const std::vector<verify::SampleOutcome> out = verify::RunSettlingStudy(p);
    benchmark::DoNotOptimize(verify::Summarize(p, VectorRecords<verify::SampleOutcome>(out)).samples);
    return static_cast<double>(o.samples) * static_cast<double>(s.simulation.steps());
  });
  state.counters["instances"] = static_cast<double>(o.samples);
}
BENCHMARK(BM_VerifyBatch)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ftq::bench

BENCHMARK_MAIN();
