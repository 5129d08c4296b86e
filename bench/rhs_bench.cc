// One right-hand side of the closed loop per instance (reference vs batched), and the elementwise
// functions the batched path vectorises (std:: per value vs Pack<8> kernels).
//
// Items are instance-RHS evaluations (or function values): items_per_second compares directly.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include "bench_util.h"
#include "ftq/closed_loop.h"
#include "ftq/trajectory.h"

namespace ftq::bench {
namespace {

using LanePack = Pack<kLanes>;

/// kLanes closed-loop states from the middle of paper flights (t = 2 s, distinct initial states),
/// so that every error, estimate and angle is non-trivial.
struct RhsInputs {
  static constexpr double kT = 2.0;
  KernelParams<double> k;
  std::array<std::array<double, kStateSize>, kLanes> x;
  DesiredT<double> d;
  RhsInputs() {
    const BatchProblem pb = PaperProblem(kLanes, kT);
    const BatchResult r = SimulateBatch(pb, {.threads = 1});
    const Instance& in = pb.instances[0];
    k = MakeKernelParams(in.plant, in.gains, in.controller, in.model());
    for (int l = 0; l < kLanes; ++l) x[l] = r.instances[l].final_state;
    const Desired v = EvaluateTrajectory(pb.trajectories[0], kT);
    for (int i = 0; i < 3; ++i) {
      d.p[i] = v.p[i];
      d.v[i] = v.v[i];
    }
    d.yaw = v.yaw;
  }
};
const RhsInputs& Inputs() {
  static const RhsInputs inputs;
  return inputs;
}

template <class Math>
void BM_RhsScalar(benchmark::State& state) {
  const RhsInputs& in = Inputs();
  double dx[kStateSize], applied[4];
  ControlOutput<double> out;
  int l = 0;
  for (auto _ : state) {
    EvaluateClosedLoop<Math>(in.k, in.x[l].data(), in.d,
                             static_cast<const Exogenous<double>*>(nullptr), dx, out, applied);
    benchmark::DoNotOptimize(dx);
    benchmark::ClobberMemory();
    l = (l + 1) % kLanes;
  }
  state.SetItemsProcessed(state.iterations());
}
/// The reference path: T = double, ReferenceMath (pow, 25-node RBF sum), std:: functions.
BENCHMARK_TEMPLATE(BM_RhsScalar, ReferenceMath)->Name("BM_RhsPerInstance/reference");
/// T = double with the FastMath policy (shared log, factorised RBF sum) but std::exp/std::log.
BENCHMARK_TEMPLATE(BM_RhsScalar, FastMath)->Name("BM_RhsPerInstance/scalar_fastmath");

/// The batched path: T = Pack<8>, FastMath, vector kernels; one call = kLanes instance-RHS.
void BM_RhsBatched(benchmark::State& state) {
  const RhsInputs& in = Inputs();
  KernelParams<LanePack> k;
  const double* src = reinterpret_cast<const double*>(&in.k);
  LanePack* dst = reinterpret_cast<LanePack*>(&k);
  for (size_t f = 0; f < sizeof(KernelParams<double>) / sizeof(double); ++f) dst[f] = LanePack(src[f]);
  LanePack x[kStateSize], dx[kStateSize], applied[4];
  for (int i = 0; i < kStateSize; ++i) {
    for (int l = 0; l < kLanes; ++l) x[i][l] = in.x[l][i];
  }
  DesiredT<LanePack> d;
  for (int i = 0; i < 3; ++i) {
    d.p[i] = in.d.p[i];
    d.v[i] = in.d.v[i];
  }
  d.yaw = in.d.yaw;
  ControlOutput<LanePack> out;
  for (auto _ : state) {
    EvaluateClosedLoop<FastMath>(k, x, d,
                                 static_cast<const Exogenous<LanePack>*>(nullptr), dx, out, applied);
    benchmark::DoNotOptimize(dx);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kLanes);
}
BENCHMARK(BM_RhsBatched)->Name("BM_RhsPerInstance/batched");

// ---- elementwise functions: 1024 values per iteration over the ranges the closed loop uses ----

constexpr int kValues = 1024;
std::vector<double> Values(double lo, double hi) {
  std::vector<double> v(kValues);
  Rng rng(3, 0);
  for (double& x : v) x = rng.Uniform(lo, hi);
  return v;
}

template <class F>
void RunScalar(benchmark::State& state, const std::vector<double>& v, F f) {
  for (auto _ : state) {
    double acc = 0;
    for (double x : v) acc += f(x);
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * kValues);
}
template <class F>
void RunPack(benchmark::State& state, const std::vector<double>& v, F f) {
  std::vector<LanePack> p(kValues / kLanes);
  for (int i = 0; i < kValues; ++i) p[i / kLanes][i % kLanes] = v[i];
  for (auto _ : state) {
    LanePack acc(0.0);
    for (const LanePack& x : p) acc = acc + f(x);
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * kValues);
}

void BM_ExpStd(benchmark::State& s) { RunScalar(s, Values(-30, 5), [](double x) { return std::exp(x); }); }
void BM_ExpPack(benchmark::State& s) { RunPack(s, Values(-30, 5), [](const LanePack& x) { return Exp(x); }); }
void BM_LogStd(benchmark::State& s) { RunScalar(s, Values(1e-6, 10), [](double x) { return std::log(x); }); }
void BM_LogPack(benchmark::State& s) { RunPack(s, Values(1e-6, 10), [](const LanePack& x) { return Log(x); }); }
void BM_SinCosStd(benchmark::State& s) {
  RunScalar(s, Values(-1.5, 1.5), [](double x) { return std::sin(x) + std::cos(x); });
}
void BM_SinCosPack(benchmark::State& s) {
  RunPack(s, Values(-1.5, 1.5), [](const LanePack& x) {
    LanePack sn, cs;
    SinCos(x, sn, cs);
    return sn + cs;
  });
}
void BM_AtanStd(benchmark::State& s) { RunScalar(s, Values(-3, 3), [](double x) { return std::atan(x); }); }
void BM_AtanPack(benchmark::State& s) { RunPack(s, Values(-3, 3), [](const LanePack& x) { return Atan(x); }); }
void BM_AsinStd(benchmark::State& s) { RunScalar(s, Values(-1, 1), [](double x) { return std::asin(x); }); }
void BM_AsinPack(benchmark::State& s) { RunPack(s, Values(-1, 1), [](const LanePack& x) { return Asin(x); }); }
BENCHMARK(BM_ExpStd)->Name("BM_Elementwise/exp/std");
BENCHMARK(BM_ExpPack)->Name("BM_Elementwise/exp/pack8");
BENCHMARK(BM_LogStd)->Name("BM_Elementwise/log/std");
BENCHMARK(BM_LogPack)->Name("BM_Elementwise/log/pack8");
BENCHMARK(BM_SinCosStd)->Name("BM_Elementwise/sincos/std");
BENCHMARK(BM_SinCosPack)->Name("BM_Elementwise/sincos/pack8");
BENCHMARK(BM_AtanStd)->Name("BM_Elementwise/atan/std");
BENCHMARK(BM_AtanPack)->Name("BM_Elementwise/atan/pack8");
BENCHMARK(BM_AsinStd)->Name("BM_Elementwise/asin/std");
BENCHMARK(BM_AsinPack)->Name("BM_Elementwise/asin/pack8");

}  // namespace
}  // namespace ftq::bench

BENCHMARK_MAIN();
