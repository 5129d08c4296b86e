// No heap allocation inside a step (issue 3). This program replaces the global operator new, so
// it counts every allocation the simulator makes; a run of 10× the steps must make exactly as
// many allocations as the short run (set-up only). It is its own test program so that the
// replacement touches no other test.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "ftq/simulate.h"

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return ::operator new(size, align); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept { return ::operator new(size, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace ftq {
namespace {

/// Allocations made while f runs.
template <class F>
long long CountAllocations(F&& f) {
  const long long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

TEST(AllocationCounter, SeesAnAllocation) {
  // the counter itself works: a test that cannot fail would prove nothing below
  const long long n = CountAllocations([] {
    std::vector<double> v(100);
    v[7] = 1.0;
    EXPECT_EQ(v[7], 1.0);
  });
  EXPECT_GE(n, 1);
}

/// A batch touching every per-step path: several trajectories, recording, disturbances and
/// measurement noise, actuator limits, an instance that diverges halfway.
BatchProblem EveryPathProblem(double t_end) {
  BatchProblem pb;
  pb.simulation.t_end = t_end;
  TrajectorySpec helix;
  helix.type = TrajectoryType::kHelix;
  pb.trajectories = {TrajectorySpec{}, helix};
  for (int i = 0; i < 20; ++i) {
    Instance in;
    in.trajectory = i % 2;
    in.initial.position = {0.1 * (i % 5), -0.05 * (i % 3), 0.0};
    in.plant.actuator_limits = i % 3 == 0;
    if (i % 4 == 1) {
      in.disturbances.gust_sigma = {0.2, 0.2, 0.1};
      in.disturbances.noise_attitude = {1e-3, 1e-3, 1e-3};
      in.noise_stream = static_cast<std::uint64_t>(i);
    }
    pb.instances.push_back(in);
  }
  pb.simulation.max_position_error = 2.0;
  pb.instances[5].initial.position = {1.9, 0.0, 0.0};  // leaves the 2-m error bound within steps
  pb.record = {0, 7};
  return pb;
}

TEST(NoAllocationInsideSteps, BatchedPathAllocatesTheSameForTenTimesTheSteps) {
  const BatchProblem short_run = EveryPathProblem(0.1), long_run = EveryPathProblem(1.0);
  SimulateBatch(short_run, {.threads = 1});  // warm-up: one-time library initialisation
  const long long a = CountAllocations([&] { SimulateBatch(short_run, {.threads = 1}); });
  const long long b = CountAllocations([&] { SimulateBatch(long_run, {.threads = 1}); });
  EXPECT_EQ(a, b) << "allocations: " << a << " for 100 steps, " << b << " for 1000 steps";
  EXPECT_GT(a, 0);  // results and recordings are allocated, once, before the steps
}

TEST(NoAllocationInsideSteps, ZeroOrderHoldPathToo) {
  BatchProblem short_run = EveryPathProblem(0.1), long_run = EveryPathProblem(1.0);
  for (BatchProblem* pb : {&short_run, &long_run}) {
    for (Instance& in : pb->instances) in.controller.control_rate = 250.0;
  }
  SimulateBatch(short_run, {.threads = 1});
  const long long a = CountAllocations([&] { SimulateBatch(short_run, {.threads = 1}); });
  const long long b = CountAllocations([&] { SimulateBatch(long_run, {.threads = 1}); });
  EXPECT_EQ(a, b);
}

TEST(NoAllocationInsideSteps, ReferencePathAllocatesTheSameForTenTimesTheSteps) {
  const BatchProblem short_run = EveryPathProblem(0.1), long_run = EveryPathProblem(1.0);
  for (int i : {0, 1, 5}) {  // plain, noisy, diverging
    Recording rec_a, rec_b;
    const long long a = CountAllocations([&] {
      SimulateReference(short_run.instances[i], short_run.trajectories[0], short_run.simulation, &rec_a);
    });
    const long long b = CountAllocations([&] {
      SimulateReference(long_run.instances[i], long_run.trajectories[0], long_run.simulation, &rec_b);
    });
    EXPECT_EQ(a, b) << "instance " << i;
  }
}

TEST(NoAllocationInValidation, AValidBatchBuildsNoString) {
  // messages are built only for the field that fails (issue 13)
  BatchProblem pb = EveryPathProblem(0.1);
  for (int i = 0; i < 200; ++i) {
    Instance in = pb.instances[i % 20];
    in.controller_model = in.plant;
    in.disturbances.noise_velocity = {1e-3, 0, 0};
    pb.instances.push_back(in);
  }
  EXPECT_EQ(CountAllocations([&] { pb.Validate(); }), 0);
  pb.instances[150].controller_model->mass = -1.0;
  try {
    pb.Validate();
    FAIL() << "an invalid mass passed";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "instances[150].controller_model.mass");
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("instances[150].controller_model.mass = -1 violates", 0), 0u) << message;
  }
}

}  // namespace
}  // namespace ftq
