// RK4 steps of the closed loop: the batched path against batch size and threads, and the scalar
// baselines measured in the same run — the project's reference path (SimulateReference: one
// instance, double, ReferenceMath, with metrics and checks) and the same model integrated the way a
// C++ user would write it, boost::odeint's runge_kutta4 on a std::array<double, 24> state.
//
// Every iteration flies the paper scenario (SPEC §3–§4, safeguard on) for kHorizonS from distinct
// initial states; items = instance-steps, so items_per_second is instance-steps/s and "one RK4
// step" costs 1 / items_per_second. The per-call set-up of SimulateBatch (validation, parameters,
// the TBB arena) is inside the timing and amortised over the kSteps steps.
#include <benchmark/benchmark.h>

#include <array>
#include <boost/numeric/odeint.hpp>

#include "bench_util.h"
#include "ftq/closed_loop.h"
#include "ftq/trajectory.h"

namespace ftq::bench {
namespace {

constexpr double kHorizonS = 0.5;  // 500 steps of 1 ms

/// Batched path: args (instances, threads). Real time: the TBB workers are not the main thread.
void BM_RK4StepBatched(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  FlyBatch(state, PaperProblem(n, kHorizonS), threads);
}
BENCHMARK(BM_RK4StepBatched)
    ->ArgNames({"instances", "threads"})
    ->ArgsProduct({{1, 8, 64, 512, 4096}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// The scalar reference path: one instance per call, with metrics and divergence checks.
void BM_RK4StepReference(benchmark::State& state) {
  const BatchProblem pb = PaperProblem(1, kHorizonS);
  for (auto _ : state) {
    InstanceResult r = SimulateReference(pb.instances[0], pb.trajectories[0], pb.simulation);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * InstanceSteps(pb)));
}
BENCHMARK(BM_RK4StepReference)->UseRealTime()->Unit(benchmark::kMillisecond);

/// boost::odeint runge_kutta4 over the reference right-hand side (no metrics, no checks): the
/// closed loop as a C++ user would integrate it.
using OdeState = std::array<double, kStateSize>;
struct PaperSystem {
  KernelParams<double> k;
  TrajectorySpec trajectory;
  void operator()(const OdeState& x, OdeState& dxdt, double t) const {
    const Desired v = EvaluateTrajectory(trajectory, t);
    DesiredT<double> d;
    for (int i = 0; i < 3; ++i) {
      d.p[i] = v.p[i];
      d.v[i] = v.v[i];
    }
    d.yaw = v.yaw;
    ControlOutput<double> out;
    double applied[4];
    EvaluateClosedLoop<ReferenceMath>(k, x.data(), d,
                                      static_cast<const Exogenous<double>*>(nullptr), dxdt.data(),
                                      out, applied);
  }
};

void BM_RK4StepOdeint(benchmark::State& state) {
  const BatchProblem pb = PaperProblem(1, kHorizonS);
  const Instance& in = pb.instances[0];
  PaperSystem sys{MakeKernelParams(in.plant, in.gains, in.controller, in.model()), pb.trajectories[0]};
  OdeState x0{};
  for (int i = 0; i < 3; ++i) {
    x0[kPos + i] = in.initial.position[i];
    x0[kAtt + i] = in.initial.attitude[i];
    x0[kRate + i] = in.initial.body_rates[i];
  }
  {  // command filter starts at the first command, as in the simulator
    OdeState dx;
    ControlOutput<double> out;
    const Desired v = EvaluateTrajectory(sys.trajectory, 0.0);
    DesiredT<double> d{{v.p[0], v.p[1], v.p[2]}, {v.v[0], v.v[1], v.v[2]}, v.yaw};
    EvaluateController<ReferenceMath>(sys.k, x0.data(), AttitudeTrig<double>(x0.data() + kAtt), d,
                                      dx.data(), out);
    for (int j = 0; j < 3; ++j) x0[kZeta1 + j] = out.att_d[j];
  }
  const long long steps = pb.simulation.steps();
  const double dt = pb.simulation.dt;
  boost::numeric::odeint::runge_kutta4<OdeState> stepper;
  for (auto _ : state) {
    OdeState x = x0;
    for (long long s = 0; s < steps; ++s) stepper.do_step(sys, x, static_cast<double>(s) * dt, dt);
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * steps));
}
BENCHMARK(BM_RK4StepOdeint)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ftq::bench

BENCHMARK_MAIN();
