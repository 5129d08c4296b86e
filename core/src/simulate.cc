#include "ftq/simulate.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "ftq/baselines.h"
#include "ftq/counter_rng.h"
#include "ftq/trajectory.h"

namespace ftq {

const char* const kRecordHeader =
    "t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,xd,yd,zd,phid,thetad,psid,U1,U2,U3,U4";

KernelParams<double> MakeKernelParams(const PlantParams& pl, const Gains& g,
                                      const ControllerOptions& c, const PlantParams& model) {
  KernelParams<double> k{};
  k.model_mass = model.mass;
  for (int i = 0; i < 3; ++i) k.model_inertia[i] = model.inertia[i];
  k.mass = pl.mass;
  k.inv_mass = 1.0 / pl.mass;
  k.gravity = pl.gravity;
  const auto& J = pl.inertia;
  for (int i = 0; i < 3; ++i) {
    k.inertia[i] = J[i];
    k.inv_inertia[i] = 1.0 / J[i];
  }
  k.coriolis[0] = (J[1] - J[2]) / J[0];
  k.coriolis[1] = (J[2] - J[0]) / J[1];
  k.coriolis[2] = (J[0] - J[1]) / J[2];
  k.rotor_inertia = pl.rotor_inertia;
  // The flight controller mixes U into rotor speeds with the coefficients it believes in; the truth
  // rotors turn those speeds into forces with theirs. Equal coefficients: the identity, exactly.
  k.inv_4ct = 1.0 / (4.0 * model.thrust_coefficient);
  k.inv_2lct = 1.0 / (2.0 * model.arm_length * model.thrust_coefficient);
  k.inv_4cq = 1.0 / (4.0 * model.torque_coefficient);
  k.mixer_mismatch = (model.thrust_coefficient != pl.thrust_coefficient ||
                      model.torque_coefficient != pl.torque_coefficient ||
                      model.arm_length != pl.arm_length)
                         ? 1.0
                         : 0.0;
  k.thrust_coefficient = pl.thrust_coefficient;
  k.arm_ct = pl.arm_length * pl.thrust_coefficient;
  k.torque_coefficient = pl.torque_coefficient;
  k.drag_over_mass = pl.drag_coefficient / pl.mass;
  k.gyro_paper = pl.gyro == GyroModel::kPaper ? 1.0 : 0.0;
  k.actuator_limits = pl.actuator_limits ? 1.0 : 0.0;
  k.max_rotor_speed_sq = pl.max_rotor_speed * pl.max_rotor_speed;
  for (int i = 0; i < 3; ++i) {
    k.wind_accel[i] = pl.wind_force[i] / pl.mass;
    k.body_torque[i] = pl.body_torque[i];
  }
  const double nu = g.nu;
  for (int i = 0; i < 3; ++i) {
    k.rho11[i] = g.rho11[i];
    k.rho12[i] = g.rho12[i];
    k.rho21[i] = g.rho21[i];
    k.rho22[i] = g.rho22[i];
    k.lambda11[i] = g.lambda11[i];
    k.lambda12[i] = g.lambda12[i];
    k.lambda21[i] = g.lambda21[i];
    k.lambda22[i] = g.lambda22[i];
    k.beta_att[i] = g.beta_att[i];
    k.beta_pos[i] = g.beta_pos[i];
    // eq. (19): β̄1 = −(2−ν) ε1^(2ν−2) ρ12, β̄2 = −(ν−1) ε1^(2ν−4) ρ12; eq. (43) likewise with ε2, λ12
    k.att_beta1[i] = -(2.0 - nu) * std::pow(g.eps1, 2 * nu - 2) * g.rho12[i];
    k.att_beta2[i] = -(nu - 1.0) * std::pow(g.eps1, 2 * nu - 4) * g.rho12[i];
    k.pos_beta1[i] = -(2.0 - nu) * std::pow(g.eps2, 2 * nu - 2) * g.lambda12[i];
    k.pos_beta2[i] = -(nu - 1.0) * std::pow(g.eps2, 2 * nu - 4) * g.lambda12[i];
  }
  k.exp_mu = 2.0 * g.mu - 1.0;
  k.exp_nu = 2.0 * g.nu - 1.0;
  k.eps1 = g.eps1;
  k.eps2 = g.eps2;
  k.inv_2a = 1.0 / (2.0 * g.a);
  k.inv_2a_tilde = 1.0 / (2.0 * g.a_tilde);
  k.norm_switching = c.switching == Switching::kNorm ? 1.0 : 0.0;
  k.network = c.network ? 1.0 : 0.0;
  k.safeguard = c.safeguard ? 1.0 : 0.0;
  k.kappa_g = c.kappa * pl.gravity;
  k.tan_tilt_max = std::tan(c.tilt_max);
  k.filter_s = c.filter_bandwidth;
  k.filter_2s = 2.0 * c.filter_bandwidth;
  k.filter_2s2 = 2.0 * c.filter_bandwidth * c.filter_bandwidth;
  return k;
}

const char* CauseName(DivergenceCause c) {
  switch (c) {
    case DivergenceCause::kNone: return "none";
    case DivergenceCause::kNonFinite: return "non_finite";
    case DivergenceCause::kAttitudeLimit: return "attitude_limit";
    case DivergenceCause::kPositionError: return "position_error";
    case DivergenceCause::kArcsinDomain: return "arcsin_domain";
  }
  return "unknown";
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

template <class T>
using MaskOf = decltype(std::declval<T>() < std::declval<T>());
inline void SetLaneMask(bool& m, int, bool value) { m = value; }
template <int L>
inline void SetLaneMask(Mask<L>& m, int lane, bool value) {
  m.c[lane / Mask<L>::kW][lane % Mask<L>::kW] = value ? -1 : 0;
}

/// The metric sums of every lane of a block, updated once per step with lane-parallel arithmetic
/// (no loop over lanes). Each lane's sums see exactly the operations of a scalar accumulation.
template <class T>
struct LaneMetrics {
  T ise_pos{0.0}, iae_pos{0.0}, itae_pos{0.0};
  T ise_att{0.0}, iae_att{0.0}, itae_att{0.0};
  T effort_thrust{0.0}, effort_torque{0.0}, max_thrust{0.0};
  T max_pos_sq{0.0}, max_att_sq{0.0}, min_cos_tilt{1.0};
  T last_pos_above{-1.0}, last_att_above{-1.0};  ///< last step index above the settling tolerance

  void Add(double step, double t_rel, double w, const T& pos_sq, const T& att_sq, const T* u,
           const T& cos_tilt, double tol_pos_sq, double tol_att_sq) {
    last_pos_above = Select(pos_sq > tol_pos_sq, T(step), last_pos_above);
    last_att_above = Select(att_sq > tol_att_sq, T(step), last_att_above);
    const T ep = Sqrt(pos_sq), ea = Sqrt(att_sq);
    const double wt = w * t_rel;
    ise_pos = ise_pos + w * pos_sq;
    iae_pos = iae_pos + w * ep;
    itae_pos = itae_pos + wt * ep;
    ise_att = ise_att + w * att_sq;
    iae_att = iae_att + w * ea;
    itae_att = itae_att + wt * ea;
    effort_thrust = effort_thrust + w * (u[0] * u[0]);
    effort_torque = effort_torque + w * (u[1] * u[1] + u[2] * u[2] + u[3] * u[3]);
    max_thrust = Max(max_thrust, u[0]);
    max_pos_sq = Max(max_pos_sq, pos_sq);
    max_att_sq = Max(max_att_sq, att_sq);
    min_cos_tilt = Min(min_cos_tilt, cos_tilt);
  }

  /// Lane `l`'s Metrics over `duration` = `last_step`·dt. `diverged`: the run did not reach t_end,
  /// so nothing settled.
  void Finish(int l, Metrics& m, double duration, double t0, double dt, long long last_step,
              bool diverged) const {
    m.ise_position = LaneOf(ise_pos, l);
    m.iae_position = LaneOf(iae_pos, l);
    m.itae_position = LaneOf(itae_pos, l);
    m.ise_attitude = LaneOf(ise_att, l);
    m.iae_attitude = LaneOf(iae_att, l);
    m.itae_attitude = LaneOf(itae_att, l);
    m.control_effort_thrust = LaneOf(effort_thrust, l);
    m.control_effort_torque = LaneOf(effort_torque, l);
    m.max_thrust = LaneOf(max_thrust, l);
    m.duration = duration;
    // the last sample (t_end) is at or below the tolerance iff the last step above it came earlier
    const double pos_above = LaneOf(last_pos_above, l), att_above = LaneOf(last_att_above, l);
    m.position_settled = !diverged && pos_above < static_cast<double>(last_step);
    m.attitude_settled = !diverged && att_above < static_cast<double>(last_step);
    m.settling_time_position = t0 + (pos_above + 1.0) * dt;
    m.settling_time_attitude = t0 + (att_above + 1.0) * dt;
    m.rms_position = duration > 0 ? std::sqrt(m.ise_position / duration) : 0.0;
    m.rms_attitude = duration > 0 ? std::sqrt(m.ise_attitude / duration) : 0.0;
    m.max_position = std::sqrt(LaneOf(max_pos_sq, l));
    m.max_attitude = std::sqrt(LaneOf(max_att_sq, l));
    m.max_tilt = std::acos(std::clamp(LaneOf(min_cos_tilt, l), -1.0, 1.0));
  }
};

/// The random processes of DisturbanceParams (params.h) for every lane of a block, advanced once
/// per step with lane-parallel arithmetic (issue 13: drawn lane by lane with libm, they cost more
/// than the closed loop). Deviates come from the counter-based generator of ftq/counter_rng.h: the
/// draw of step s uses normals 18·s + j of the lane's stream (seed, noise_stream) — j = 0..11 the
/// sensor noise of (p, v, Θ, Ω), 12..14 the gust drive, 15..17 the torque drive — and s = 0 gives
/// the stationary start of the two coloured processes (j = 0..2 gust, 3..5 torque). Every value is
/// a pure function of (seed, stream, step): any block width, thread count or replay of one
/// instance draws the same bits, and the reference path (T = double) too. A zero σ gives +0.
template <class T>
struct BlockNoise {
  static constexpr int kPairsPerStep = 9;  ///< 18 normal deviates per step
  Exogenous<T> exo;                        ///< this step's values, read by the closed loop
  crng::LaneKeys<T> key;
  T sigma[12];                   ///< σ of the sensor noise of (p, v, Θ, Ω) [m, m/s, rad, rad/s]
  T gust[3], torque[3];          ///< Ornstein–Uhlenbeck states: force [N], torque [N m]
  T gust_drive[3], torque_drive[3];  ///< σ·sqrt(1 − decay²): the stationary σ is kept
  T gust_decay, torque_decay;    ///< exp(−dt/τ)
  T inv_mass;                    ///< of the truth plant [1/kg]
  bool pair_used[kPairsPerStep] = {};  ///< some lane has a non-zero σ in the pair
  std::uint64_t draws = 0;       ///< steps drawn so far

  /// Lane l's parameters (gust and torque hold their stationary σ until Start()).
  void SetLane(int l, const DisturbanceParams& d, std::uint64_t stream, double dt, double mass) {
    key.Set(l, crng::StreamKey(static_cast<std::uint64_t>(d.seed), stream));
    const Vec3* sig[4] = {&d.noise_position, &d.noise_velocity, &d.noise_attitude,
                          &d.noise_body_rates};
    for (int g = 0; g < 4; ++g) {
      for (int i = 0; i < 3; ++i) LaneRef(sigma[3 * g + i], l) = (*sig[g])[i];
    }
    const double gd = std::exp(-dt / d.gust_time_constant);
    const double td = std::exp(-dt / d.torque_time_constant);
    LaneRef(gust_decay, l) = gd;
    LaneRef(torque_decay, l) = td;
    LaneRef(inv_mass, l) = 1.0 / mass;
    for (int i = 0; i < 3; ++i) {
      LaneRef(gust[i], l) = d.gust_sigma[i];
      LaneRef(torque[i], l) = d.torque_sigma[i];
      LaneRef(gust_drive[i], l) = d.gust_sigma[i] * std::sqrt(1.0 - gd * gd);
      LaneRef(torque_drive[i], l) = d.torque_sigma[i] * std::sqrt(1.0 - td * td);
    }
    const double sd[18] = {d.noise_position[0],   d.noise_position[1],   d.noise_position[2],
                           d.noise_velocity[0],   d.noise_velocity[1],   d.noise_velocity[2],
                           d.noise_attitude[0],   d.noise_attitude[1],   d.noise_attitude[2],
                           d.noise_body_rates[0], d.noise_body_rates[1], d.noise_body_rates[2],
                           d.gust_sigma[0],       d.gust_sigma[1],       d.gust_sigma[2],
                           d.torque_sigma[0],     d.torque_sigma[1],     d.torque_sigma[2]};
    for (int p = 0; p < kPairsPerStep; ++p) {
      pair_used[p] = pair_used[p] || sd[2 * p] > 0.0 || sd[2 * p + 1] > 0.0;
    }
  }

  /// After every lane is set: the stationary start of the coloured processes, then the values of
  /// the first step (t_0).
  void Start() {
    T z[6];
    for (int p = 0; p < 3; ++p) crng::NormalPair(key, p, z[2 * p], z[2 * p + 1]);
    for (int i = 0; i < 3; ++i) {
      gust[i] = Select(gust[i] > 0.0, gust[i] * z[i], T(0.0));
      torque[i] = Select(torque[i] > 0.0, torque[i] * z[3 + i], T(0.0));
    }
    draws = 0;
    Draw();
  }

  /// Fills `exo` with this step's values, then advances the coloured processes.
  void Draw() {
    const std::uint64_t first_pair = kPairsPerStep * ++draws;
    T z[2 * kPairsPerStep];
    for (int p = 0; p < kPairsPerStep; ++p) {
      if (pair_used[p]) {
        crng::NormalPair(key, first_pair + p, z[2 * p], z[2 * p + 1]);
      } else {
        z[2 * p] = z[2 * p + 1] = T(0.0);
      }
    }
    for (int i = 0; i < 12; ++i) exo.noise[i] = Select(sigma[i] > 0.0, sigma[i] * z[i], T(0.0));
    for (int i = 0; i < 3; ++i) {
      exo.force_accel[i] = gust[i] * inv_mass;
      exo.torque[i] = torque[i];
      gust[i] = Select(gust_drive[i] > 0.0, gust_decay * gust[i] + gust_drive[i] * z[12 + i], gust[i]);
      torque[i] = Select(torque_drive[i] > 0.0, torque_decay * torque[i] + torque_drive[i] * z[15 + i],
                         torque[i]);
    }
  }
};

/// kLanesOf<T> instances flown together by one control law `Law` (FtbnnLaw, PidLaw, Se3Law: the law
/// is a compile-time choice, so the step has no dispatch): parameters, state, the integrator's
/// scratch, metric sums, and where their results go. Everything a noise-free step touches lives
/// here (no allocation, no other per-instance memory), so sizeof(Block) / lanes is the memory per
/// instance.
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

ControlSchedule ScheduleOf(const ControllerOptions& c, const SimOptions& sim) {
  ControlSchedule s;
  s.hold = c.control_rate > 0.0;
  s.every = ControlEvery(c, sim);
  s.period = sim.dt * static_cast<double>(s.every);
  return s;
}

template <class Math, class T, class Law>
void RunBlock(Block<T, Law>& b, const SimOptions& sim, const ControlSchedule& control,
              const SettlingTolerances& settle) {
  using M = MaskOf<T>;
  constexpr int L = kLanesOf<T>;
  const long long n_steps = sim.steps();
  const long long rec_every = sim.record_every();
  const double dt = sim.dt, t0 = sim.t_start;
  const double angle_limit = sim.divergence_angle_deg * M_PI / 180.0;
  const double pos_limit_sq = sim.max_position_error * sim.max_position_error;
  const double tol_pos_sq = settle.position * settle.position;
  const double tol_att_sq = settle.attitude * settle.attitude;
  const bool hold = control.hold;

  M alive;
  for (int l = 0; l < L; ++l) SetLaneMask(alive, l, l < b.active);
  int n_alive = b.active;
  b.sums = LaneMetrics<T>{};
  T* x = b.x;            // t_k
  T* other = b.x_other;  // t_{k−1}, then the stage state
  T* const ks = b.k_stage;
  T* const ksum = b.k_sum;
  T* const held = b.held;
  T* const applied = b.applied;
  ControlOutput<T>& out = b.out;
  DesiredT<T>& d = b.d;
  T stage_asin_ok = T(1.0);
  Exogenous<T>* exo = nullptr;
  if (b.noise != nullptr) exo = &b.noise->exo;  // holds the values of t_0 (BlockNoise::Start)

  // Command filter starts at the first command: ζ1 = Θ_d(t0), ζ2 = 0 (SPEC §4).
  b.DesiredAt(t0, d);
  {
    const AttitudeTrig<T> tr(x + kAtt);
    Law::template Evaluate<Math>(b.k, b.g, x, tr, d, ks, out);  // noise-free: the filter's start
    if constexpr (Law::kCommandFilter) {
      for (int j = 0; j < 3; ++j) {
        x[kZeta1 + j] = out.att_d[j];
        x[kZeta2 + j] = T(0.0);
      }
    }
    for (int i = 0; i < 4; ++i) held[i] = out.u[i];
  }
  for (int i = 0; i < kStateSize; ++i) other[i] = x[i];

  long long last_step = 0;
  for (long long step = 0;; ++step) {
    const double t = t0 + static_cast<double>(step) * dt;
    b.DesiredAt(t, d);
    if (exo != nullptr && step > 0) b.noise->Draw();
    if (!hold) {
      EvaluateClosedLoop<Math, Law>(b.k, x, d, exo, ks, out, applied, b.g);  // k1
    } else {
      if (step % control.every == 0) {
        // Tick of the zero-order hold (SPEC §4): the controller reads the (measured) plant state,
        // computes U1..U4 and the derivatives of its own states, holds U for the period, and
        // advances its states by one forward-Euler step x_c ← x_c + T_c·ẋ_c(t_c).
        EvaluateMeasuredController<Math, Law>(b.k, x, AttitudeTrig<T>(x + kAtt), d, exo, ks, out, b.g);
        for (int i = 0; i < 4; ++i) held[i] = out.u[i];
        for (int i = kVarthetaHat; i < kStateSize; ++i) x[i] = x[i] + control.period * ks[i];
      }
      EvaluateHeldPlant(b.k, x, held, exo, ks, applied);  // k1
    }

    // ---- checks: lane-parallel; the per-lane cause only when some lane failed ----
    T finite_probe = applied[0] + applied[1] + applied[2] + applied[3];
    for (int i = 0; i < kStateSize; ++i) finite_probe = finite_probe + x[i];
    // true tracking errors (the controller's ξ1, Z1 are of the measured state when there is noise)
    T pos_sq = T(0.0), att_sq = T(0.0);
    for (int i = 0; i < 3; ++i) {
      const T ep = x[kPos + i] - d.p[i];
      const T ea = i < 2 ? x[kAtt + i] - out.att_d[i] : WrapAngle(x[kAtt + i] - out.att_d[i]);
      pos_sq = pos_sq + ep * ep;
      att_sq = att_sq + ea * ea;
    }
    const M failed =
        alive && (!(IsFinite(finite_probe) && IsFinite(pos_sq) && IsFinite(att_sq)) ||
                  (out.asin_ok == 0.0) || (stage_asin_ok == 0.0) ||
                  (Abs(x[kAtt]) >= angle_limit) || (Abs(x[kAtt + 1]) >= angle_limit) ||
                  (pos_sq > pos_limit_sq));
    if (AnyLane(failed)) [[unlikely]] {
      for (int l = 0; l < L; ++l) {
        if (!LaneOf(failed, l)) continue;
        DivergenceCause cause = DivergenceCause::kNone;
        double value = 0;
        const double phi = LaneOf(x[kAtt], l), theta = LaneOf(x[kAtt + 1], l);
        if (!std::isfinite(LaneOf(finite_probe, l)) || !std::isfinite(LaneOf(pos_sq, l)) ||
            !std::isfinite(LaneOf(att_sq, l))) {
          cause = DivergenceCause::kNonFinite;
        } else if (LaneOf(out.asin_ok, l) == 0.0 || LaneOf(stage_asin_ok, l) == 0.0) {
          cause = DivergenceCause::kArcsinDomain;
          value = LaneOf(out.u[0], l);
        } else if (std::fabs(phi) >= angle_limit || std::fabs(theta) >= angle_limit) {
          cause = DivergenceCause::kAttitudeLimit;
          value = std::max(std::fabs(phi), std::fabs(theta)) * 180.0 / M_PI;
        } else {
          cause = DivergenceCause::kPositionError;
          value = std::sqrt(LaneOf(pos_sq, l));
        }
        InstanceResult& r = *b.result[l];
        r.status = Status::kDiverged;
        r.diverged_at = t;
        r.cause = cause;
        r.cause_value = value;
        b.sums.Finish(l, r.metrics, t - t0, t0, dt, step, /*diverged=*/true);
        for (int i = 0; i < kStateSize; ++i) {
          r.final_state[i] = LaneOf(other[i], l);
          LaneRef(x[i], l) = LaneOf(other[i], l);  // freeze the lane at its last good state
        }
        SetLaneMask(alive, l, false);
        --n_alive;
      }
      if (n_alive == 0) break;
    }

    // ---- metrics and recording at t_k ----
    const double weight = step < n_steps ? dt : 0.0;
    b.sums.Add(static_cast<double>(step), t - t0, weight, pos_sq, att_sq, applied,
               Cos(x[kAtt]) * Cos(x[kAtt + 1]), tol_pos_sq, tol_att_sq);
    if (b.any_recording && step % rec_every == 0) {
      for (int l = 0; l < L; ++l) {
        if (!LaneOf(alive, l) || b.recording[l] == nullptr) continue;
        RecordRow row;
        row[0] = t;
        for (int i = 0; i < 12; ++i) row[1 + i] = LaneOf(x[i], l);
        for (int i = 0; i < 3; ++i) {
          row[13 + i] = LaneOf(d.p[i], l);
          row[16 + i] = LaneOf(out.att_d[i], l);
        }
        for (int i = 0; i < 4; ++i) row[19 + i] = LaneOf(applied[i], l);
        b.recording[l]->rows.push_back(row);  // capacity reserved: no allocation here
      }
    }
    last_step = step;
    if (step == n_steps) break;

    // ---- classical RK4; `other` (t_{k−1}, no longer needed) holds the stage states ----
    const double half = 0.5 * dt;
    for (int i = 0; i < kStateSize; ++i) {
      ksum[i] = ks[i];
      other[i] = x[i] + half * ks[i];
    }
    if (!hold) b.DesiredAt(t + half, d);
    const auto stage = [&](const T* xs) {
      if (hold) {
        EvaluateHeldPlant(b.k, xs, held, exo, ks, applied);
        return;
      }
      EvaluateClosedLoop<Math, Law>(b.k, xs, d, exo, ks, out, applied, b.g);
      stage_asin_ok = Min(stage_asin_ok, out.asin_ok);
    };
    stage_asin_ok = T(1.0);
    stage(other);  // k2
    for (int i = 0; i < kStateSize; ++i) {
      ksum[i] = ksum[i] + 2.0 * ks[i];
      other[i] = x[i] + half * ks[i];
    }
    stage(other);  // k3
    for (int i = 0; i < kStateSize; ++i) {
      ksum[i] = ksum[i] + 2.0 * ks[i];
      other[i] = x[i] + dt * ks[i];
    }
    if (!hold) b.DesiredAt(t0 + static_cast<double>(step + 1) * dt, d);
    stage(other);  // k4
    const double sixth = dt / 6.0;
    for (int i = 0; i < kStateSize; ++i) other[i] = x[i] + sixth * (ksum[i] + ks[i]);
    if (n_alive < L) {  // stopped lanes (and padding) stay at their frozen state
      for (int i = 0; i < kStateSize; ++i) other[i] = Select(alive, other[i], x[i]);
    }
    std::swap(x, other);  // x: t_{k+1}; other: t_k
  }

  for (int l = 0; l < L; ++l) {
    if (!LaneOf(alive, l)) continue;
    InstanceResult& r = *b.result[l];
    r.status = Status::kOk;
    b.sums.Finish(l, r.metrics, static_cast<double>(last_step) * dt, t0, dt, last_step,
                  /*diverged=*/false);
    for (int i = 0; i < kStateSize; ++i) r.final_state[i] = LaneOf(x[i], l);
  }
}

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
    x[kZeta1 + i] = 0.0;  // set from Θ_d(t0) by RunBlock
    x[kZeta2 + i] = 0.0;
  }
}

/// The law's own gains of one instance.
template <class Law>
typename Law::template Params<double> MakeLawParams(const Instance& in) {
  typename Law::template Params<double> g{};
  if constexpr (Law::kType == ControllerType::kPid) g = MakePidKernelParams(in.pid);
  if constexpr (Law::kType == ControllerType::kSe3) g = MakeSe3KernelParams(in.se3);
  return g;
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

constexpr int kKernelFields = sizeof(KernelParams<double>) / sizeof(double);

template <int L>
void SetLane(KernelParams<Pack<L>>& dst, int lane, const KernelParams<double>& src) {
  static_assert(sizeof(KernelParams<Pack<L>>) == kKernelFields * sizeof(Pack<L>),
                "KernelParams must be a flat array of P");
  const double* s = reinterpret_cast<const double*>(&src);
  Pack<L>* d = reinterpret_cast<Pack<L>*>(&dst);
  for (int i = 0; i < kKernelFields; ++i) d[i][lane] = s[i];
}

template <class Law, int L>
void SetLane(typename Law::template Params<Pack<L>>& dst, int lane,
             typename Law::template Params<double>& src) {
  Law::ForEachField(dst, src, [lane](Pack<L>* d, const double* s) {
    for (int i = 0; i < 3; ++i) d[i][lane] = s[i];
  });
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

/// Fills block `b` with the instances order[first, first + active) and flies it.
template <class Law, int L>
void FlyBlock(const BatchProblem& pb, BatchResult& res, const std::vector<Recording*>& rec_of,
              const std::vector<int>& order, int first, int active, const ControlSchedule& control) {
  Block<Pack<L>, Law> b;
  BlockNoise<Pack<L>> noise;  // touched only when some lane is noisy
  b.active = active;
  for (int l = 0; l < L; ++l) {
    // padding lanes repeat the block's first instance and are never reported
    const int idx = order[first + (l < b.active ? l : 0)];
    const Instance& in = pb.instances[idx];
    SetLane(b.k, l, MakeKernelParams(in.plant, in.gains, in.controller, in.model()));
    auto g = MakeLawParams<Law>(in);
    SetLane<Law, L>(b.g, l, g);
    double x0[kStateSize];
    LoadInitialState(in.initial, Law::kType, x0);
    for (int i = 0; i < kStateSize; ++i) b.x[i][l] = x0[i];
    const TrajectorySpec* spec = &pb.trajectories[in.trajectory];
    int u = 0;
    while (u < b.n_traj && b.traj[u] != spec) ++u;
    if (u == b.n_traj) b.traj[b.n_traj++] = spec;
    b.lane_traj[l] = u;
    b.result[l] = l < b.active ? &res.instances[idx] : nullptr;
    b.recording[l] = l < b.active ? rec_of[idx] : nullptr;
    b.any_recording = b.any_recording || b.recording[l] != nullptr;
    if (in.disturbances.any()) b.noise = &noise;
  }
  if (b.noise != nullptr) {
    for (int l = 0; l < L; ++l) {
      const Instance& in = pb.instances[order[first + (l < b.active ? l : 0)]];
      noise.SetLane(l, in.disturbances, in.noise_stream, pb.simulation.dt, in.plant.mass);
    }
    noise.Start();
  }
  RunBlock<FastMath>(b, pb.simulation, control, pb.settling);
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
               const ControlSchedule& control, int threads) {
  std::vector<int> order;
  const std::vector<BlockSpan> blocks = GroupBlocks(pb, L, order);
  auto run_blocks = [&](const tbb::blocked_range<int>& range) {
    for (int blk = range.begin(); blk != range.end(); ++blk) {
      const BlockSpan& s = blocks[blk];
      WithLaw(s.type, [&](auto law) {
        FlyBlock<decltype(law), L>(pb, res, rec_of, order, s.first, s.active, control);
      });
    }
  };
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(blocks.size()), 1), run_blocks,
                      tbb::simple_partitioner());
  });
}

}  // namespace

namespace {

/// Runs `validate(prefix)` for a part of instances[i] (or trajectories[i]) under an empty prefix;
/// only when that fails is the full "instances[i].field" built and the part validated again under
/// it, so that the error names the instance. A valid part builds no string (issue 13: validation
/// made ~4000 allocations per SimulateBatch call).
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
    ValidatePart("instances", i, "plant", [&](const std::string& p) { in.plant.Validate(p); });
    if (in.controller_model) {
      ValidatePart("instances", i, "controller_model",
                   [&](const std::string& p) { in.controller_model->Validate(p); });
    }
    ValidatePart("instances", i, "gains", [&](const std::string& p) { in.gains.Validate(p); });
    ValidatePart("instances", i, "pid", [&](const std::string& p) { in.pid.Validate(p); });
    ValidatePart("instances", i, "se3", [&](const std::string& p) { in.se3.Validate(p); });
    ValidatePart("instances", i, "controller",
                 [&](const std::string& p) { in.controller.Validate(p); });
    ValidatePart("instances", i, "initial", [&](const std::string& p) { in.initial.Validate(p); });
    ValidatePart("instances", i, "disturbances",
                 [&](const std::string& p) { in.disturbances.Validate(p); });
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
  if (!(settling.position > 0.0) || !(settling.attitude > 0.0)) {
    throw FieldError("settling", "settling tolerances must be > 0");
  }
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
    FlyBlocks<kLanes>(pb, res, rec_of, control, threads);
  } else {
    FlyBlocks<kNarrowLanes>(pb, res, rec_of, control, threads);
  }
  return res;
}

std::size_t BatchBytesPerInstance(bool with_noise) {
  return (sizeof(Block<Pack<kLanes>>) + (with_noise ? sizeof(BlockNoise<Pack<kLanes>>) : 0)) /
         kLanes;
}

namespace {

/// The reference path of one instance under law `Law` (b.k and b.g already set).
template <class Law>
void FlyReference(Block<double, Law>& b, const Instance& in, const TrajectorySpec& traj,
                  const SimOptions& sim, Recording* recording, const SettlingTolerances& settling,
                  InstanceResult* result) {
  LoadInitialState(in.initial, Law::kType, b.x);
  b.active = 1;
  b.traj[0] = &traj;
  b.n_traj = 1;
  b.result[0] = result;
  if (recording != nullptr) {
    recording->rows.clear();
    recording->rows.reserve(sim.steps() / sim.record_every() + 1);
  }
  b.recording[0] = recording;
  b.any_recording = recording != nullptr;
  BlockNoise<double> noise;
  if (in.disturbances.any()) {
    noise.SetLane(0, in.disturbances, in.noise_stream, sim.dt, in.plant.mass);
    noise.Start();
    b.noise = &noise;
  }
  RunBlock<ReferenceMath>(b, sim, ScheduleOf(in.controller, sim), settling);
}

}  // namespace

InstanceResult SimulateReference(const Instance& in, const TrajectorySpec& traj,
                                 const SimOptions& sim, Recording* recording,
                                 const SettlingTolerances& settling) {
  sim.Validate();
  in.plant.Validate();
  if (in.controller_model) in.controller_model->Validate("controller_model");
  in.gains.Validate();
  in.controller.Validate();
  in.initial.Validate();
  in.disturbances.Validate();
  traj.Validate();
  in.pid.Validate();
  in.se3.Validate();
  InstanceResult result;
  WithLaw(in.controller.type, [&](auto law) {
    using Law = decltype(law);
    Block<double, Law> b;
    b.k = MakeKernelParams(in.plant, in.gains, in.controller, in.model());
    b.g = MakeLawParams<Law>(in);
    FlyReference(b, in, traj, sim, recording, settling, &result);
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
  in.trajectory = 0;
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
