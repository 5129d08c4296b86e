#include "ftq/simulate.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <sstream>

#include "ftq/baselines.h"
#include "block_runner.h"

namespace ftq {

const char* const kRecordHeader =
    "t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,xd,yd,zd,phid,thetad,psid,U1,U2,U3,U4";

const char* CauseName(DivergenceCause c) {
  static constexpr const char* kNames[] = {"none", "non_finite", "attitude_limit", "position_error",
                                           "arcsin_domain"};
  return kNames[static_cast<int>(c)];
}

std::string DescribeCause(const InstanceResult& r, const SimOptions& sim) {
  std::ostringstream s;
  s.precision(6);
  switch (r.cause) {
    case DivergenceCause::kNone: return "";
    case DivergenceCause::kNonFinite: s << "non-finite state or control"; break;
    case DivergenceCause::kAttitudeLimit:
      s << "|roll| or |pitch| = " << r.cause_value << " deg reached the limit "
        << sim.divergence_angle_deg << " deg";
      break;
    case DivergenceCause::kPositionError:
      s << "position error " << r.cause_value << " m exceeded " << sim.max_position_error << " m";
      break;
    case DivergenceCause::kArcsinDomain:
      s << "arcsin argument of eq. (3) outside [-1, 1] (thrust U1 = " << r.cause_value << " N)";
      break;
  }
  return s.str();
}

namespace {

using internal::Block;
using internal::BlockNoise;
using internal::BlockRunner;
using internal::ControlSchedule;
using internal::ScheduleOf;

/// The initial closed-loop state; the controller states [12, 24) are the law's own (baselines.h):
/// ϑ̂(0), θ̂(0) and the filter for ftbnn, zero integrators (and unused zeros) for the others.
void LoadInitialState(const InitialState& s, ControllerType type, double* x) {
  const bool ftbnn = type == ControllerType::kFtbnn;
  for (int i = 0; i < 3; ++i) {
    x[kPos + i] = s.position[i];
    x[kVel + i] = s.velocity[i];
    x[kAtt + i] = s.attitude[i];
    x[kRate + i] = s.body_rates[i];
    x[kVarthetaHat + i] = ftbnn ? s.vartheta_hat[i] : 0.0;
    x[kThetaHat + i] = ftbnn ? s.theta_hat[i] : 0.0;
    x[kZeta1 + i] = 0.0;  // set from Θ_d(t0) by StartControllerStates
    x[kZeta2 + i] = 0.0;
  }
}

/// Calls f(Law{}) for the law of `type`: the one dispatch, once per block (or reference run).
template <class F>
void WithLaw(ControllerType type, F&& f) {
  switch (type) {
    case ControllerType::kFtbnn: f(FtbnnLaw{}); return;
    case ControllerType::kPid: f(PidLaw{}); return;
    case ControllerType::kSe3: f(Se3Law{}); return;
  }
}

/// Block widths of the batched path: kLanes (two vector registers per operator, the faster per
/// instance) or one register's worth, so that a small batch still spreads over the threads. Every
/// lane runs the same per-register arithmetic either way, so the width changes no result bit
/// (tests/core/fast_math_test.cc checks it).
constexpr int kNarrowLanes = simd::kNativeLanes < kLanes ? simd::kNativeLanes : kLanes;
/// Time of a narrow block relative to a wide one (bench/rhs_bench: 8 lanes run at 78 % of the
/// per-instance rate of 16, so a block of 8 takes 0.64 of a block of 16).
constexpr double kNarrowBlockCost = 0.64;

/// True when wide blocks finish the batch sooner: blocks per thread (the busiest thread's share)
/// times the cost of a block.
bool UseWideBlocks(int n, int threads) {
  const auto rounds = [&](int lanes) {
    const int blocks = (n + lanes - 1) / lanes;
    return static_cast<double>((blocks + threads - 1) / threads);
  };
  return rounds(kLanes) <= rounds(kNarrowLanes) * kNarrowBlockCost;
}

/// Instance memory of the batched path (issue 3: ≤ 2 KB per instance): the whole block — state,
/// integrator scratch, parameters, metric sums, noise processes — per lane.
static_assert(sizeof(Block<Pack<kLanes>>) <= 2048 * kLanes, "block state exceeds 2 KB per instance");
static_assert(sizeof(Block<Pack<kLanes>, PidLaw>) <= 2048 * kLanes, "pid block exceeds 2 KB per instance");
static_assert(sizeof(Block<Pack<kLanes>, Se3Law>) <= 2048 * kLanes, "se3 block exceeds 2 KB per instance");

/// What lane l of a block flies, and where its result and recording go (nullptr: not reported).
struct LaneSpec {
  const Instance* instance;
  const TrajectorySpec* trajectory;
  InstanceResult* result;
  Recording* recording;
};

/// Fills a block of type T (double: the reference path, Pack<L>: the batched) with the lanes
/// `lane(l)`, l < kLanesOf<T>, of which [0, active) are real instances, and flies it.
template <class Math, class Law, class T, class LaneFn>
void FlyBlock(int active, LaneFn&& lane, const SimOptions& sim, const ControlSchedule& control,
              const SettlingTolerances& settling) {
  constexpr int L = kLanesOf<T>;
  Block<T, Law> b;
  BlockNoise<T> noise;  // touched only when some lane is noisy
  b.active = active;
  for (int l = 0; l < L; ++l) {
    const LaneSpec s = lane(l);
    const Instance& in = *s.instance;
    SetKernelLane(b.k, l, MakeKernelParams(in.plant, in.gains, in.controller, in.model()));
    if constexpr (Law::kType == ControllerType::kPid) SetLawLane<Law, T>(b.g, l, in.pid);
    if constexpr (Law::kType == ControllerType::kSe3) SetLawLane<Law, T>(b.g, l, in.se3);
    double x0[kStateSize];
    LoadInitialState(in.initial, Law::kType, x0);
    for (int i = 0; i < kStateSize; ++i) LaneRef(b.x[i], l) = x0[i];
    const int u = static_cast<int>(std::find(b.traj, b.traj + b.n_traj, s.trajectory) - b.traj);
    if (u == b.n_traj) b.traj[b.n_traj++] = s.trajectory;
    b.lane_traj[l] = u;
    b.result[l] = s.result;
    b.recording[l] = s.recording;
    b.any_recording = b.any_recording || s.recording != nullptr;
    if (in.disturbances.any()) b.noise = &noise;
  }
  if (b.noise != nullptr) {
    for (int l = 0; l < L; ++l) {
      const Instance& in = *lane(l).instance;
      noise.SetLane(l, in.disturbances, in.noise_stream, sim.dt, in.plant.mass);
    }
    noise.Start();
  }
  BlockRunner<Math, Law, T>(b, sim, control, settling).Run();
}

/// One block of the batch: instances order[first, first + active), all of one controller type.
struct BlockSpan {
  ControllerType type;
  int first, active;
};

/// Instances grouped by controller type (ftbnn, pid, se3; in index order within a type), cut into
/// blocks of L. The grouping depends on the problem only, never on the thread count; a batch of
/// one type keeps the index order, so its blocks are exactly those of a single-law batch.
std::vector<BlockSpan> GroupBlocks(const BatchProblem& pb, int lanes, std::vector<int>& order) {
  const int n = static_cast<int>(pb.instances.size());
  order.clear();
  std::vector<BlockSpan> blocks;
  for (ControllerType type : {ControllerType::kFtbnn, ControllerType::kPid, ControllerType::kSe3}) {
    const int start = static_cast<int>(order.size());
    for (int i = 0; i < n; ++i) {
      if (pb.instances[i].controller.type == type) order.push_back(i);
    }
    const int end = static_cast<int>(order.size());
    for (int f = start; f < end; f += lanes) blocks.push_back({type, f, std::min(lanes, end - f)});
  }
  return blocks;
}

template <int L>
void FlyBlocks(const BatchProblem& pb, BatchResult& res, const std::vector<Recording*>& rec_of,
               const ControlSchedule& control, int threads, const std::atomic<bool>* cancel) {
  std::vector<int> order;
  const std::vector<BlockSpan> blocks = GroupBlocks(pb, L, order);
  auto run_blocks = [&](const tbb::blocked_range<int>& range) {
    for (int blk = range.begin(); blk != range.end(); ++blk) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) return;
      const BlockSpan& s = blocks[blk];
      // padding lanes repeat the block's first instance and are never reported
      const auto lane = [&](int l) {
        const int idx = order[s.first + (l < s.active ? l : 0)];
        const Instance& in = pb.instances[idx];
        return LaneSpec{&in, &pb.trajectories[in.trajectory], l < s.active ? &res.instances[idx] : nullptr,
                        l < s.active ? rec_of[idx] : nullptr};
      };
      WithLaw(s.type, [&](auto law) {
        FlyBlock<FastMath, decltype(law), Pack<L>>(s.active, lane, pb.simulation, control, pb.settling);
      });
    }
  };
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(blocks.size()), 1), run_blocks,
                      tbb::simple_partitioner());
  });
}

/// Every validated part of an instance, once (BatchProblem::Validate, SimulateReference):
/// check(field, validate), validate(prefix) the part's Validate under that prefix.
template <class Check>
void CheckInstanceParts(const Instance& in, Check&& check) {
  check("plant", [&](const std::string& p) { in.plant.Validate(p); });
  if (in.controller_model) {
    check("controller_model", [&](const std::string& p) { in.controller_model->Validate(p); });
  }
  check("gains", [&](const std::string& p) { in.gains.Validate(p); });
  check("pid", [&](const std::string& p) { in.pid.Validate(p); });
  check("se3", [&](const std::string& p) { in.se3.Validate(p); });
  check("controller", [&](const std::string& p) { in.controller.Validate(p); });
  check("initial", [&](const std::string& p) { in.initial.Validate(p); });
  check("disturbances", [&](const std::string& p) { in.disturbances.Validate(p); });
}

/// Runs `validate(prefix)` for a part of instances[i] (or trajectories[i]) under an empty prefix;
/// only when that fails is the full "instances[i].field" built and the part validated again under
/// it, so that the error names the instance. A valid part builds no string (no allocation).
template <class F>
void ValidatePart(const char* array, std::size_t i, const char* field, F&& validate) {
  try {
    validate(std::string());
  } catch (const FieldError&) {
    validate(std::string(array) + "[" + std::to_string(i) + "]" + (*field ? "." : "") + field);
    throw;  // not reached: the same part fails the same way under its full name
  }
}

}  // namespace

void SettlingTolerances::Validate(const std::string& p) const {
  // the paths are joined only on failure: a valid batch validates without allocating
  for (const auto& [key, v] : {std::pair{".position", position}, {".attitude", attitude}}) {
    if (!(v > 0.0 && std::isfinite(v))) RequireField(false, p + key, v, p + key + " > 0");
  }
}

void BatchProblem::Validate() const {
  simulation.Validate();
  if (trajectories.empty()) throw FieldError("trajectories", "trajectories is empty");
  for (size_t t = 0; t < trajectories.size(); ++t) {
    ValidatePart("trajectories", t, "", [&](const std::string& p) { trajectories[t].Validate(p); });
  }
  const long long control_every =
      instances.empty() ? 1 : ControlEvery(instances[0].controller, simulation);
  const bool hold = !instances.empty() && instances[0].controller.control_rate > 0.0;
  for (size_t i = 0; i < instances.size(); ++i) {
    const Instance& in = instances[i];
    CheckInstanceParts(in, [i](const char* field, const auto& validate) {
      ValidatePart("instances", i, field, validate);
    });
    if (in.trajectory < 0 || in.trajectory >= static_cast<int>(trajectories.size())) [[unlikely]] {
      const std::string p = "instances[" + std::to_string(i) + "]";
      throw FieldError(p + ".trajectory", p + ".trajectory = " + std::to_string(in.trajectory) +
                                              " is not an index into trajectories");
    }
    if (ControlEvery(in.controller, simulation) != control_every ||
        (in.controller.control_rate > 0.0) != hold) [[unlikely]] {
      const std::string p = "instances[" + std::to_string(i) + "]";
      throw FieldError(p + ".controller.control_rate",
                       p + ".controller.control_rate differs from instances[0]: one batch shares "
                           "one controller rate");
    }
  }
  settling.Validate("settling");
  for (int r : record) {
    if (r < 0 || r >= static_cast<int>(instances.size())) {
      throw FieldError("record", "record index " + std::to_string(r) + " is not an instance");
    }
  }
}

BatchResult SimulateBatch(const BatchProblem& pb, const BatchOptions& options) {
  pb.Validate();
  BatchResult res;
  const int n = static_cast<int>(pb.instances.size());
  res.instances.resize(n);
  const long long rows = pb.simulation.steps() / pb.simulation.record_every() + 1;
  std::vector<Recording*> rec_of(n, nullptr);
  res.recordings.resize(pb.record.size());
  for (size_t r = 0; r < pb.record.size(); ++r) {
    res.recordings[r].instance = pb.record[r];
    res.recordings[r].rows.reserve(rows);
    rec_of[pb.record[r]] = &res.recordings[r];
  }
  if (n == 0) return res;
  const ControlSchedule control = ScheduleOf(pb.instances[0].controller, pb.simulation);
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  if (UseWideBlocks(n, threads)) {
    FlyBlocks<kLanes>(pb, res, rec_of, control, threads, options.cancel);
  } else {
    FlyBlocks<kNarrowLanes>(pb, res, rec_of, control, threads, options.cancel);
  }
  return res;
}

std::size_t BatchBytesPerInstance(bool with_noise) {
  return (sizeof(Block<Pack<kLanes>>) + (with_noise ? sizeof(BlockNoise<Pack<kLanes>>) : 0)) /
         kLanes;
}

InstanceResult SimulateReference(const Instance& in, const TrajectorySpec& traj,
                                 const SimOptions& sim, Recording* recording,
                                 const SettlingTolerances& settling) {
  sim.Validate();
  traj.Validate();
  CheckInstanceParts(in, [](const char* field, const auto& validate) { validate(field); });
  if (recording != nullptr) {
    recording->rows.clear();
    recording->rows.reserve(sim.steps() / sim.record_every() + 1);
  }
  InstanceResult result;
  WithLaw(in.controller.type, [&](auto law) {
    FlyBlock<ReferenceMath, decltype(law), double>(
        1, [&](int) { return LaneSpec{&in, &traj, &result, recording}; }, sim,
        ScheduleOf(in.controller, sim), settling);
  });
  return result;
}

Instance InstanceFromScenario(const Scenario& s) {
  Instance in;
  in.plant = s.plant;
  in.gains = s.gains;
  in.pid = s.pid;
  in.se3 = s.se3;
  in.controller = s.controller;
  in.initial = s.initial;
  in.disturbances = s.disturbances;
  return in;
}

BatchProblem ProblemFromScenario(const Scenario& s, bool record) {
  BatchProblem pb;
  pb.simulation = s.simulation;
  pb.trajectories = {s.trajectory};
  pb.instances = {InstanceFromScenario(s)};
  if (record) pb.record = {0};
  return pb;
}

}  // namespace ftq
