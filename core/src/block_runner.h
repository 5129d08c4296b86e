// The driver shared by the reference path (T = double, one instance) and the batched path
// (T = Pack<L>, L instances): a Block holds everything a step touches, a BlockRunner flies it over
// the horizon. Private to core (simulate.cc instantiates it).
//
// One step from t_k = t_0 + k·dt, in the order the runner's members take:
//   1. StepStart: the exogenous values of the step, then the derivative k1 at (t_k, x_k) — the
//      closed loop (continuous control) or, under the zero-order hold, the controller's tick at
//      t_c = t_0 + j·T_c and the plant under the held U;
//   2. CheckLanes: divergence checks on every lane at once, the per-lane cause only on failure;
//   3. RecordSample: metric sums and recorded rows at t_k;
//   4. Advance: one RK4 step (ftq/rk4.h) of every live lane.
// The control law is a template parameter (`Law`: FtbnnLaw of closed_loop.h, PidLaw and Se3Law of
// baselines.h), so a block flies one law with static dispatch and no virtual call in the step;
// `Math` is the numerical policy (ReferenceMath for the reference path, FastMath for the batched).
#pragma once

#include <cmath>
#include <utility>

#include "block_noise.h"
#include "ftq/closed_loop.h"
#include "ftq/rk4.h"
#include "ftq/simulate.h"
#include "ftq/trajectory.h"
#include "lane_metrics.h"

namespace ftq::internal {

/// kLanesOf<T> instances flown together by one control law: parameters, state, the integrator's scratch, metric sums,
/// and where their results go. Everything a noise-free step touches lives here (no allocation, no
/// other per-instance memory), so sizeof(Block<T>) / lanes is the memory per instance.
template <class T, class Law = FtbnnLaw>
struct Block {
  static constexpr int L = kLanesOf<T>;
  KernelParams<T> k;
  [[no_unique_address]] typename Law::template Params<T> g;  ///< the law's own gains (none for ftbnn)
  T x[kStateSize];        ///< state at t_k (initial state on entry, final state on exit)
  T x_other[kStateSize];  ///< state at t_{k−1} between steps; the RK4 stage state within a step
  T k_stage[kStateSize];  ///< derivative of the current RK4 stage
  T k_sum[kStateSize];    ///< k1 + 2 k2 + 2 k3 so far
  T held[4], applied[4];
  ControlOutput<T> out;
  DesiredT<T> d;
  LaneMetrics<T> sums;
  int active = 0;                        ///< lanes [0, active) are real instances
  const TrajectorySpec* traj[L] = {};    ///< distinct trajectories of the block
  int n_traj = 0;
  int lane_traj[L] = {};                 ///< index into traj per lane
  InstanceResult* result[L] = {};
  Recording* recording[L] = {};
  bool any_recording = false;            ///< some lane is recorded
  BlockNoise<T>* noise = nullptr;        ///< set when some lane has random disturbances

  void DesiredAt(double t, DesiredT<T>& d) const {
    if (n_traj == 1) {
      const ftq::Desired v = EvaluateTrajectory(*traj[0], t);
      for (int i = 0; i < 3; ++i) {
        d.p[i] = T(v.p[i]);
        d.v[i] = T(v.v[i]);
        d.a[i] = T(v.a[i]);
      }
      d.yaw = T(v.yaw);
      return;
    }
    ftq::Desired values[L];
    for (int u = 0; u < n_traj; ++u) values[u] = EvaluateTrajectory(*traj[u], t);
    for (int l = 0; l < L; ++l) {
      const ftq::Desired& v = values[lane_traj[l]];
      for (int i = 0; i < 3; ++i) {
        LaneRef(d.p[i], l) = v.p[i];
        LaneRef(d.v[i], l) = v.v[i];
        LaneRef(d.a[i], l) = v.a[i];
      }
      LaneRef(d.yaw, l) = v.yaw;
    }
  }
};

/// When the controller acts (SPEC §4): inside every RK4 stage (continuous), or at the ticks
/// t_c = t_0 + k·T_c of a zero-order hold, every `every` steps.
struct ControlSchedule {
  bool hold = false;    ///< zero-order hold (controller.control_rate > 0)
  long long every = 1;  ///< steps per controller period T_c
  double period = 0.0;  ///< T_c = every·dt [s]
};

inline ControlSchedule ScheduleOf(const ControllerOptions& c, const SimOptions& sim) {
  ControlSchedule s;
  s.hold = c.control_rate > 0.0;
  s.every = ControlEvery(c, sim);
  s.period = sim.dt * static_cast<double>(s.every);
  return s;
}

/// Flies one Block over [t_0, t_end] with control law `Law` and writes every lane's result.
template <class Math, class Law, class T>
class BlockRunner {
 public:
  BlockRunner(Block<T, Law>& b, const SimOptions& sim, const ControlSchedule& control,
              const SettlingTolerances& settle)
      : b_(b), control_(control), n_steps_(sim.steps()), rec_every_(sim.record_every()),
        dt_(sim.dt), t0_(sim.t_start), angle_limit_(sim.divergence_angle_deg * M_PI / 180.0),
        pos_limit_sq_(sim.max_position_error * sim.max_position_error),
        tol_pos_sq_(settle.position * settle.position),
        tol_att_sq_(settle.attitude * settle.attitude) {}

  void Run() {
    Start();
    long long last_step = 0;
    for (long long step = 0;; ++step) {
      const double t = t0_ + static_cast<double>(step) * dt_;
      StepStart(step, t);
      T pos_sq, att_sq;
      TrackingErrors(pos_sq, att_sq);
      CheckLanes(step, t, pos_sq, att_sq);
      if (n_alive_ == 0) break;
      RecordSample(step, t, pos_sq, att_sq);
      last_step = step;
      if (step == n_steps_) break;
      Advance(step, t);
    }
    FinishLanes(last_step);
  }

 private:
  using M = MaskOf<T>;
  static constexpr int L = kLanesOf<T>;

  void Start() {
    for (int l = 0; l < L; ++l) SetLaneMask(alive_, l, l < b_.active);
    n_alive_ = b_.active;
    b_.sums = LaneMetrics<T>{};
    x_ = b_.x;
    other_ = b_.x_other;
    if (b_.noise != nullptr) exo_ = &b_.noise->exo;  // Start() of the noise drew the t_0 values
    DesiredAt(t0_);
    StartControllerStates<Math, Law>(b_.k, b_.g, x_, b_.d, b_.k_stage, b_.out);  // noise-free
    for (int i = 0; i < 4; ++i) b_.held[i] = b_.out.u[i];
    for (int i = 0; i < kStateSize; ++i) other_[i] = x_[i];
  }

  void DesiredAt(double t) {
    if (t == d_time_) return;  // stages 2 and 3 share t_k + dt/2
    b_.DesiredAt(t, b_.d);
    d_time_ = t;
  }

  /// The continuous closed loop at (t, xs): U and all 24 derivatives; the worst arcsin flag of
  /// the step's stages is kept for the next step's checks.
  void ClosedLoop(double t, const T* xs, T* dx) {
    DesiredAt(t);
    EvaluateClosedLoop<Math, Law>(b_.k, xs, b_.d, exo_, dx, b_.out, b_.applied, b_.g);
  }

  /// Step start: this step's exogenous values, then k1 at (t_k, x_k) into b_.k_stage.
  void StepStart(long long step, double t) {
    DesiredAt(t);
    if (exo_ != nullptr && step > 0) b_.noise->Draw();
    if (!control_.hold) {
      ClosedLoop(t, x_, b_.k_stage);
      return;
    }
    if (step % control_.every == 0) {
      // Tick of the zero-order hold (SPEC §4): the controller reads the (measured) plant state,
      // computes U1..U4 and the derivatives of its own states, holds U for the period, and
      // advances its states by one forward-Euler step x_c ← x_c + T_c·ẋ_c(t_c).
      EvaluateMeasuredController<Math, Law>(b_.k, x_, AttitudeTrig<T>(x_ + kAtt), b_.d, exo_,
                                            b_.k_stage, b_.out, b_.g);
      for (int i = 0; i < 4; ++i) b_.held[i] = b_.out.u[i];
      for (int i = kVarthetaHat; i < kStateSize; ++i) {
        x_[i] = x_[i] + control_.period * b_.k_stage[i];
      }
    }
    EvaluateHeldPlant(b_.k, x_, b_.held, exo_, b_.k_stage, b_.applied);
  }

  /// True tracking errors ‖ξ1‖², ‖Z1‖² at t_k (the controller's ξ1, Z1 are of the measured state
  /// when there is noise).
  void TrackingErrors(T& pos_sq, T& att_sq) const {
    T ea[3];
    AttitudeError(x_ + kAtt, b_.out.att_d, ea);
    pos_sq = T(0.0);
    att_sq = T(0.0);
    for (int i = 0; i < 3; ++i) {
      const T ep = x_[kPos + i] - b_.d.p[i];
      pos_sq = pos_sq + ep * ep;
      att_sq = att_sq + ea[i] * ea[i];
    }
  }

  /// Divergence checks, lane-parallel; a failed lane is finished and frozen (FailLane).
  void CheckLanes(long long step, double t, const T& pos_sq, const T& att_sq) {
    const T* applied = b_.applied;
    T finite_probe = applied[0] + applied[1] + applied[2] + applied[3];
    for (int i = 0; i < kStateSize; ++i) finite_probe = finite_probe + x_[i];
    const M failed =
        alive_ && (!(IsFinite(finite_probe) && IsFinite(pos_sq) && IsFinite(att_sq)) ||
                   (b_.out.asin_ok == 0.0) || (stage_asin_ok_ == 0.0) ||
                   (Abs(x_[kAtt]) >= angle_limit_) || (Abs(x_[kAtt + 1]) >= angle_limit_) ||
                   (pos_sq > pos_limit_sq_));
    if (!AnyLane(failed)) [[likely]] return;
    for (int l = 0; l < L; ++l) {
      if (LaneOf(failed, l)) FailLane(l, step, t, finite_probe, pos_sq, att_sq);
    }
  }

  /// Lane l failed at t: its cause, its metrics over [t_0, t), and its state frozen at t_{k−1}.
  void FailLane(int l, long long step, double t, const T& finite_probe, const T& pos_sq,
                const T& att_sq) {
    DivergenceCause cause = DivergenceCause::kNone;
    double value = 0;
    const double phi = LaneOf(x_[kAtt], l), theta = LaneOf(x_[kAtt + 1], l);
    if (!std::isfinite(LaneOf(finite_probe, l)) || !std::isfinite(LaneOf(pos_sq, l)) ||
        !std::isfinite(LaneOf(att_sq, l))) {
      cause = DivergenceCause::kNonFinite;
    } else if (LaneOf(b_.out.asin_ok, l) == 0.0 || LaneOf(stage_asin_ok_, l) == 0.0) {
      cause = DivergenceCause::kArcsinDomain;
      value = LaneOf(b_.out.u[0], l);
    } else if (std::fabs(phi) >= angle_limit_ || std::fabs(theta) >= angle_limit_) {
      cause = DivergenceCause::kAttitudeLimit;
      value = std::max(std::fabs(phi), std::fabs(theta)) * 180.0 / M_PI;
    } else {
      cause = DivergenceCause::kPositionError;
      value = std::sqrt(LaneOf(pos_sq, l));
    }
    InstanceResult& r = *b_.result[l];
    r.status = Status::kDiverged;
    r.diverged_at = t;
    r.cause = cause;
    r.cause_value = value;
    b_.sums.Finish(l, r.metrics, t - t0_, t0_, dt_, step, /*diverged=*/true);
    for (int i = 0; i < kStateSize; ++i) {
      r.final_state[i] = LaneOf(other_[i], l);
      LaneRef(x_[i], l) = LaneOf(other_[i], l);  // freeze the lane at its last good state
    }
    SetLaneMask(alive_, l, false);
    --n_alive_;
  }

  /// Metric sums at t_k (left Riemann sums: the sample at t_end has weight 0) and recorded rows.
  void RecordSample(long long step, double t, const T& pos_sq, const T& att_sq) {
    const double weight = step < n_steps_ ? dt_ : 0.0;
    b_.sums.Add(static_cast<double>(step), t - t0_, weight, pos_sq, att_sq, b_.applied,
                Cos(x_[kAtt]) * Cos(x_[kAtt + 1]), tol_pos_sq_, tol_att_sq_);
    if (!b_.any_recording || step % rec_every_ != 0) return;
    for (int l = 0; l < L; ++l) {
      if (!LaneOf(alive_, l) || b_.recording[l] == nullptr) continue;
      RecordRow row;
      row[0] = t;
      for (int i = 0; i < 12; ++i) row[1 + i] = LaneOf(x_[i], l);
      for (int i = 0; i < 3; ++i) {
        row[13 + i] = LaneOf(b_.d.p[i], l);
        row[16 + i] = LaneOf(b_.out.att_d[i], l);
      }
      for (int i = 0; i < 4; ++i) row[19 + i] = LaneOf(b_.applied[i], l);
      b_.recording[l]->rows.push_back(row);  // capacity reserved: no allocation here
    }
  }

  /// One RK4 step of every lane; `other_` (t_{k−1}, no longer needed) holds the stage states and
  /// then x_{k+1}. Stopped lanes (and padding) stay at their frozen state.
  void Advance(long long step, double t) {
    const double t_next = t0_ + static_cast<double>(step + 1) * dt_;
    if (control_.hold) {
      const auto held_plant = [&](double, const T* xs, T* dx) {
        EvaluateHeldPlant(b_.k, xs, b_.held, exo_, dx, b_.applied);
      };
      Rk4Step<kStateSize>(held_plant, t, dt_, t_next, x_, b_.k_stage, other_, b_.k_stage, b_.k_sum);
    } else {
      stage_asin_ok_ = T(1.0);
      const auto closed_loop = [&](double ts, const T* xs, T* dx) {
        ClosedLoop(ts, xs, dx);
        stage_asin_ok_ = Min(stage_asin_ok_, b_.out.asin_ok);
      };
      Rk4Step<kStateSize>(closed_loop, t, dt_, t_next, x_, b_.k_stage, other_, b_.k_stage, b_.k_sum);
    }
    if (n_alive_ < L) {
      for (int i = 0; i < kStateSize; ++i) other_[i] = Select(alive_, other_[i], x_[i]);
    }
    std::swap(x_, other_);  // x: t_{k+1}; other: t_k
  }

  void FinishLanes(long long last_step) {
    for (int l = 0; l < L; ++l) {
      if (!LaneOf(alive_, l)) continue;
      InstanceResult& r = *b_.result[l];
      r.status = Status::kOk;
      b_.sums.Finish(l, r.metrics, static_cast<double>(last_step) * dt_, t0_, dt_, last_step,
                     /*diverged=*/false);
      for (int i = 0; i < kStateSize; ++i) r.final_state[i] = LaneOf(x_[i], l);
    }
  }

  Block<T, Law>& b_;
  const ControlSchedule control_;
  const long long n_steps_, rec_every_;
  const double dt_, t0_, angle_limit_, pos_limit_sq_, tol_pos_sq_, tol_att_sq_;
  M alive_;
  int n_alive_ = 0;
  T* x_ = nullptr;      ///< state at t_k
  T* other_ = nullptr;  ///< t_{k−1}, then the RK4 stage state
  T stage_asin_ok_ = T(1.0);  ///< min of the arcsin flags of the last step's stages 2–4
  Exogenous<T>* exo_ = nullptr;
  double d_time_ = std::nan("");  ///< time of b_.d
};

}  // namespace ftq::internal
