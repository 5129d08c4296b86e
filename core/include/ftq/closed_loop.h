// The closed loop of SPEC §2–§4, written once for any scalar-like type T.
//
//   T = double (or ceres::Jet) → the reference path, one instance (tests/core/jet_test.cc checks
//                                its Jet derivatives, in the states and in the gains, against
//                                finite differences);
//   T = Pack<kLanes>            → the batched path, kLanes instances per evaluation.
//
// Closed-loop state, 24 numbers per instance:
//   [0,3) p  [3,6) v  [6,9) Θ = (φ, θ, ψ)  [9,12) Ω = (p, q, r)
//   [12,15) ϑ̂ (position NN)  [15,18) θ̂ (attitude NN)  [18,21) ζ1  [21,24) ζ2 (command filter)
//
// Two numerical policies evaluate the same equations:
//   ReferenceMath: sig^a(x) by pow, ‖S(X)‖² as the plain sum over the 25 Gaussian nodes (eq. 9);
//   FastMath:      sig^(2μ−1) and sig^(2ν−1) of one value share one logarithm, and ‖S(X)‖² uses the
//                  tensor-grid factorisation Σ_k s_k² = (Σ_a g(e1 − c_a)) (Σ_b g(e2 − c_b)),
//                  g(u) = exp(−2u²/η²) = exp(−u²) for η = √2, where neighbouring centres differ by
//                  the factor exp(2u − 1): 2 exponentials per axis instead of 25 per network.
// Tests hold the two to each other (tests/core/batch_test.cc).
#pragma once

#include <cmath>

#include "ftq/kernel_params.h"
#include "ftq/pack.h"
#include "ftq/params.h"
#include "ftq/trajectory.h"

namespace ftq {

inline constexpr int kStateSize = 24;
enum StateIndex : int {
  kPos = 0, kVel = 3, kAtt = 6, kRate = 9, kVarthetaHat = 12, kThetaHat = 15, kZeta1 = 18, kZeta2 = 21
};

/// What one evaluation of the controller produces besides the derivatives.
template <class T>
struct ControlOutput {
  T u[4];          ///< U1..U4 commanded (before actuator limits)
  T xi1[3];        ///< position error ξ1 [m] (network input, with ξ2 of ControlDetail)
  T z1[3];         ///< attitude error Z1 [rad], yaw wrapped (network input, with Z2)
  T att_d[3];      ///< (φ_d, θ_d, ψ_d) [rad], unfiltered
  T asin_ok;       ///< 1 where the eq. (3) arcsin argument was in [−1, 1] up to rounding, else 0
};

/// ControlOutput and the law's intermediate signals, for callers that read them (the Lyapunov
/// check): pass it where a ControlOutput is asked for and the controller fills these too. The
/// simulator's blocks keep the plain ControlOutput, so the batched path stores none of them.
template <class T>
struct ControlDetail : ControlOutput<T> {
  T xi2[3];     ///< ξ2 = v − α2 [m/s] (network input, with ξ1)
  T alpha2[3];  ///< virtual control α2 of eq. (42) [m/s]
  T z2[3];      ///< Z2 = Ω − α1 [rad/s] (network input, with Z1)
  T alpha1[3];  ///< virtual control α1 of eq. (18) [rad/s]
};
/// True for an output type that carries ControlDetail's signals.
template <class Out>
inline constexpr bool kHasControlDetail = requires(Out& o) { o.alpha1[0]; };

// ---- numerical policies -------------------------------------------------------------------------

/// RBF grid of Lemma 2 as used in Section IV: centres {−2, −1, 0, 1, 2}² and width η = √2.
inline constexpr double kRbfCenters[5] = {-2.0, -1.0, 0.0, 1.0, 2.0};
inline constexpr double kRbfWidthSq = 2.0;  // η²

struct ReferenceMath {
  /// sig^a(x) = sign(x)|x|^a for the two exponents.
  template <class T, class P>
  static void SigPair(const T& x, const P& a_mu, const P& a_nu, T& s_mu, T& s_nu) {
    using std::pow;
    const T m = Abs(x);
    s_mu = CopySign(pow(m, a_mu), x);
    s_nu = CopySign(pow(m, a_nu), x);
  }
  /// ‖S(X)‖² = Σ_k s_k(X)², s_k = exp(−‖X − c_k‖²/η²) (eq. 9), summed node by node.
  template <class T>
  static T RbfNormSq(const T& e1, const T& e2) {
    T sum = T(0.0);
    for (double ca : kRbfCenters) {
      for (double cb : kRbfCenters) {
        const T d1 = e1 - ca, d2 = e2 - cb;
        const T s = Exp(-(d1 * d1 + d2 * d2) / kRbfWidthSq);
        sum = sum + s * s;
      }
    }
    return sum;
  }
};

struct FastMath {
  /// One logarithm for both exponents: sign(x)·exp(a·log|x|) (SigPowPair in simd/exp_log.h: one log2 and
  /// two exp2 vector kernels for Pack; std::log / std::exp for double). sig(0) = 0 without a branch.
  template <class T, class P>
  static void SigPair(const T& x, const P& a_mu, const P& a_nu, T& s_mu, T& s_nu) {
    SigPowPair(x, a_mu, a_nu, s_mu, s_nu);
  }
  /// Σ_c exp(−(u − c)²) over c ∈ {−2..2} = e^{−u²}(1 + e^{−1}(r + 1/r) + e^{−4}(r² + 1/r²)),
  /// r = e^{2u}. |u| is clamped to kAxisClamp: beyond it the sum is below 1e-262 (it returns the
  /// value at the clamp), and both exponentials stay normal numbers (ExpFinite needs no special
  /// cases).
  static constexpr double kAxisClamp = 26.6;
  template <class T>
  static T AxisSum(const T& u_raw) {
    const T u = Min(Max(u_raw, T(-kAxisClamp)), T(kAxisClamp));
    const T base = ExpFinite(-u * u);
    const T r = ExpFinite(2.0 * u);
    const T ir = 1.0 / r;
    constexpr double kE1 = 0.36787944117144233;   // e^{-1}
    constexpr double kE4 = 0.018315638888734179;  // e^{-4}
    return base * (1.0 + kE1 * (r + ir) + kE4 * (r * r + ir * ir));
  }
  template <class T>
  static T RbfNormSq(const T& e1, const T& e2) {
    static_assert(kRbfWidthSq == 2.0, "AxisSum assumes 2/η² = 1");
    return AxisSum(e1) * AxisSum(e2);
  }
};

// ---- the equations ------------------------------------------------------------------------------

/// Switched term A(z) of eqs. (19) / (43): z β1 + z³ β2 inside the ε-region, −k2 sig^(2ν−1)(z)
/// outside. `inside` decides the region (per component or on the norm).
template <class T, class P, class M>
inline T SwitchedTerm(const T& z, const T& sig_nu, const P& k2, const P& beta1, const P& beta2,
                      const M& inside) {
  return Select(inside, z * beta1 + z * z * z * beta2, -k2 * sig_nu);
}

/// x wrapped to (−π, π].
template <class T>
inline T WrapAngle(const T& x) {
  return x - (2.0 * M_PI) * Ceil((x - M_PI) / (2.0 * M_PI));
}

/// Z1 = Θ − Θ_d [rad], the yaw error wrapped to (−π, π].
template <class T>
inline void AttitudeError(const T* att, const T* att_d, T* z1) {
  for (int j = 0; j < 3; ++j) z1[j] = j < 2 ? att[j] - att_d[j] : WrapAngle(att[j] - att_d[j]);
}

/// Exogenous inputs held over one RK4 step: random force and torque, and the measurement noise
/// added to the plant state the controller sees. Absent (nullptr) = none.
template <class T>
struct Exogenous {
  T force_accel[3];  ///< random force / m [m/s²], world frame
  T torque[3];       ///< random body torque [N m]
  T noise[12];       ///< added to (p, v, Θ, Ω) as the controller measures them
};

/// Trigonometry of the attitude, shared by controller and plant.
template <class T>
struct AttitudeTrig {
  T sphi, cphi, stheta, ctheta, spsi, cpsi, ttheta;
  explicit AttitudeTrig(const T* att) {
    SinCos(att[0], sphi, cphi);
    SinCos(att[1], stheta, ctheta);
    SinCos(att[2], spsi, cpsi);
    ttheta = stheta / ctheta;
  }
};

/// Thrust-direction safeguard of SPEC §4 on a commanded acceleration Ũ (world frame, gravity not
/// included): raises Ũz so that Ũz + g ≥ κ g, then scales (Ũx, Ũy) so that the tilt ≤ tilt_max.
/// Returns Ũz + g; ut[0], ut[1] are scaled in place. Off (k.safeguard = 0): Ũz + g unchanged.
template <class T, class P>
inline T ThrustSafeguard(const KernelParams<P>& k, T* ut) {
  const auto guard = IsSet(k.safeguard);
  T uz_g = ut[2] + k.gravity;
  uz_g = Select(guard, Max(uz_g, T(k.kappa_g)), uz_g);
  const T horiz = Sqrt(ut[0] * ut[0] + ut[1] * ut[1]);
  const T horiz_max = uz_g * k.tan_tilt_max;
  const T scale = Select(guard && (horiz > horiz_max), horiz_max / horiz, T(1.0));
  ut[0] = ut[0] * scale;
  ut[1] = ut[1] * scale;
  return uz_g;
}

/// The safeguard, then eq. (3): U1 = m ‖(Ũx, Ũy, Ũz + g)‖, φ_d = asin(m(Ũx sψd − Ũy cψd)/U1),
/// θ_d = atan((Ũx cψd + Ũy sψd)/(Ũz + g)), ψ_d = yaw. Writes out.u[0], out.att_d, out.asin_ok.
template <class T, class P>
inline void ThrustAndDesiredAngles(const KernelParams<P>& k, T* ut, const T& yaw,
                                   ControlOutput<T>& out) {
  const T uz_g = ThrustSafeguard(k, ut);
  T spsi_d, cpsi_d;
  SinCos(yaw, spsi_d, cpsi_d);
  const T u1 = k.model_mass * Sqrt(ut[0] * ut[0] + ut[1] * ut[1] + uz_g * uz_g);
  T sin_arg = k.model_mass * (ut[0] * spsi_d - ut[1] * cpsi_d) / u1;
  // |arg| ≤ 1 by construction; allow rounding excess only. NaN (U1 = 0) fails the test too.
  constexpr double kAsinRounding = 1e-12;
  out.asin_ok = Select(Abs(sin_arg) <= 1.0 + kAsinRounding, T(1.0), T(0.0));
  sin_arg = Min(Max(sin_arg, T(-1.0)), T(1.0));
  out.att_d[0] = Asin(sin_arg);
  out.att_d[1] = Atan((ut[0] * cpsi_d + ut[1] * spsi_d) / uz_g);
  out.att_d[2] = yaw;
  out.u[0] = u1;
}

/// Position loop, eqs. (42)–(45): ξ1 (and ξ2, α2 for a ControlDetail) into `out`, the commanded
/// Ũ into `ut`, dϑ̂/dt into dx[12..15).
template <class Math, class T, class P, class Out>
inline void EvaluatePositionLoop(const KernelParams<P>& k, const T* x, const DesiredT<T>& d, T* dx,
                                 Out& out, T* ut) {
  const T* pos = x + kPos;
  const T* vel = x + kVel;
  for (int i = 0; i < 3; ++i) out.xi1[i] = pos[i] - d.p[i];
  const T xi1_norm = Sqrt(out.xi1[0] * out.xi1[0] + out.xi1[1] * out.xi1[1] + out.xi1[2] * out.xi1[2]);
  const auto norm_sw = IsSet(k.norm_switching);
  for (int i = 0; i < 3; ++i) {
    const T xi1 = out.xi1[i];
    T s1_mu, s1_nu;
    Math::SigPair(xi1, k.exp_mu, k.exp_nu, s1_mu, s1_nu);
    const T region = Select(norm_sw, xi1_norm, Abs(xi1));
    const T a_term = SwitchedTerm(xi1, s1_nu, k.lambda12[i], k.pos_beta1[i], k.pos_beta2[i],
                                  region < k.eps2);
    const T alpha2 = -k.lambda11[i] * s1_mu + a_term + d.v[i];  // eq. (42)
    const T xi2 = vel[i] - alpha2;
    if constexpr (kHasControlDetail<Out>) {
      out.alpha2[i] = alpha2;
      out.xi2[i] = xi2;
    }
    T s2_mu, s2_nu;
    Math::SigPair(xi2, k.exp_mu, k.exp_nu, s2_mu, s2_nu);
    const T s_sq = Math::RbfNormSq(xi1, xi2) * k.network;  // network off: ‖S‖² = 0, ϑ̂ = 0 (SPEC §7)
    const T vh = x[kVarthetaHat + i] * k.network;
    // eq. (44): Ũ_i
    ut[i] = -k.lambda21[i] * s2_mu - k.lambda22[i] * s2_nu - xi2 * k.inv_2a_tilde - xi1 -
            s_sq * xi2 * vh * k.inv_2a_tilde;
    T v_mu, v_nu;
    Math::SigPair(vh, k.exp_mu, k.exp_nu, v_mu, v_nu);
    dx[kVarthetaHat + i] = k.beta_pos[i] * (s_sq * xi2 * xi2 * k.inv_2a_tilde - v_mu - v_nu);  // (45)
  }
}

/// Attitude loop, eqs. (15)–(19), (31), (33), with the command filter of Remark 3: Z1 (and Z2, α1
/// for a ControlDetail) and U2..U4 into `out` (Θ_d already there), dθ̂/dt, dζ1/dt, dζ2/dt into
/// dx[15..24).
template <class Math, class T, class P, class Out>
inline void EvaluateAttitudeLoop(const KernelParams<P>& k, const T* x, const AttitudeTrig<T>& tr,
                                 T* dx, Out& out) {
  const auto norm_sw = IsSet(k.norm_switching);
  const T* att = x + kAtt;
  const T* rate = x + kRate;
  const T* zeta1 = x + kZeta1;
  const T* zeta2 = x + kZeta2;  // Θ̇_d := ζ2 (command filter, Remark 3)
  const T q_s_r_c = rate[1] * tr.sphi + rate[2] * tr.cphi;
  const T f1[3] = {tr.ttheta * q_s_r_c, -rate[2] * tr.sphi, tr.sphi / tr.ctheta * rate[1]};  // F1, eq. (4)
  const T inv_cphi = 1.0 / tr.cphi;
  const T lambda1_inv[3] = {T(1.0), inv_cphi, tr.ctheta * inv_cphi};  // Λ1⁻¹ = diag(1, 1/cφ, cθ/cφ)
  out.z1[0] = att[0] - out.att_d[0];
  out.z1[1] = att[1] - out.att_d[1];
  out.z1[2] = WrapAngle(att[2] - out.att_d[2]);  // yaw error wrapped to (−π, π]
  const T z1_norm = Sqrt(out.z1[0] * out.z1[0] + out.z1[1] * out.z1[1] + out.z1[2] * out.z1[2]);
  for (int j = 0; j < 3; ++j) {
    const T z1 = out.z1[j];
    T s1_mu, s1_nu;
    Math::SigPair(z1, k.exp_mu, k.exp_nu, s1_mu, s1_nu);
    const T region = Select(norm_sw, z1_norm, Abs(z1));
    const T a_term =
        SwitchedTerm(z1, s1_nu, k.rho12[j], k.att_beta1[j], k.att_beta2[j], region < k.eps1);
    // eq. (18): virtual control α1
    const T alpha1 = -k.rho11[j] * s1_mu + a_term - lambda1_inv[j] * f1[j] + lambda1_inv[j] * zeta2[j];
    const T z2 = rate[j] - alpha1;
    if constexpr (kHasControlDetail<Out>) {
      out.alpha1[j] = alpha1;
      out.z2[j] = z2;
    }
    T s2_mu, s2_nu;
    Math::SigPair(z2, k.exp_mu, k.exp_nu, s2_mu, s2_nu);
    const T s_sq = Math::RbfNormSq(z1, z2) * k.network;  // network off: ‖S‖² = 0, θ̂ = 0 (SPEC §7)
    const T th = x[kThetaHat + j] * k.network;
    // eq. (31) with S̃1⁻¹ = J
    out.u[1 + j] = k.model_inertia[j] * (-k.rho21[j] * s2_mu - k.rho22[j] * s2_nu - z1 -
                                   s_sq * z2 * th * k.inv_2a - z2 * k.inv_2a);
    T t_mu, t_nu;
    Math::SigPair(th, k.exp_mu, k.exp_nu, t_mu, t_nu);
    dx[kThetaHat + j] = k.beta_att[j] * (s_sq * z2 * z2 * k.inv_2a - t_mu - t_nu);  // eq. (33)
    // command filter: ζ̇1 = ζ2, ζ̇2 = −2sζ2 − 2s²(ζ1 − u)
    dx[kZeta1 + j] = zeta2[j];
    dx[kZeta2 + j] = -k.filter_2s * zeta2[j] - k.filter_2s2 * (zeta1[j] - out.att_d[j]);
  }
}

/// Controller of SPEC §4: writes U1..U4 and the derivatives of (ϑ̂, θ̂, ζ1, ζ2) into dx[12..24).
/// `out` is a ControlOutput<T>, or a ControlDetail<T> that also receives ξ2, α2, Z2, α1.
template <class Math, class T, class P, class Out>
inline void EvaluateController(const KernelParams<P>& k, const T* x, const AttitudeTrig<T>& tr,
                               const DesiredT<T>& d, T* dx, Out& out) {
  T ut[3];  // Ũ of eq. (44)
  EvaluatePositionLoop<Math>(k, x, d, dx, out, ut);
  ThrustAndDesiredAngles(k, ut, d.yaw, out);  // safeguard (SPEC §4), then eq. (3)
  EvaluateAttitudeLoop<Math>(k, x, tr, dx, out);
}

/// The FTBNN law as a policy of the block runner (the baselines' policies are in baselines.h): one
/// block flies one law, chosen at compile time. Its gains live in KernelParams, so Params is empty.
struct FtbnnLaw {
  static constexpr ControllerType kType = ControllerType::kFtbnn;
  static constexpr bool kCommandFilter = true;  ///< ζ1 starts at Θ_d(t0)
  template <class P>
  struct Params {};
  template <class Math, class T, class P, class Out>
  static void Evaluate(const KernelParams<P>& k, const Params<P>&, const T* x,
                       const AttitudeTrig<T>& tr, const DesiredT<T>& d, T* dx, Out& out) {
    EvaluateController<Math>(k, x, tr, d, dx, out);
  }
};

/// Rotor speeds squared from (U1..U4), eq. (46) with C_T, C_Q in the denominators (SPEC §2).
template <class T, class P>
inline void RotorSpeedsSquared(const KernelParams<P>& k, const T* u, T* w_sq) {
  const T base = u[0] * k.inv_4ct;
  w_sq[0] = base - u[2] * k.inv_2lct + u[3] * k.inv_4cq;
  w_sq[1] = base + u[1] * k.inv_2lct - u[3] * k.inv_4cq;
  w_sq[2] = base + u[2] * k.inv_2lct + u[3] * k.inv_4cq;
  w_sq[3] = base - u[1] * k.inv_2lct - u[3] * k.inv_4cq;
}

/// The allocation, inverse of eq. (46): U1 = C_T Σϖi², U2 = lC_T(ϖ2² − ϖ4²),
/// U3 = lC_T(ϖ3² − ϖ1²), U4 = C_Q(ϖ1² − ϖ2² + ϖ3² − ϖ4²).
template <class T, class P>
inline void Allocation(const KernelParams<P>& k, const T* w_sq, T* u) {
  u[0] = k.thrust_coefficient * (w_sq[0] + w_sq[1] + w_sq[2] + w_sq[3]);
  u[1] = k.arm_ct * (w_sq[1] - w_sq[3]);
  u[2] = k.arm_ct * (w_sq[2] - w_sq[0]);
  u[3] = k.torque_coefficient * (w_sq[0] - w_sq[1] + w_sq[2] - w_sq[3]);
}

/// Plant of SPEC §2: writes the derivatives of (p, v, Θ, Ω) into dx[0..12) for the commanded
/// u = (U1..U4) commanded; the controller's mixer (eq. 46 with its model's coefficients) turns them
/// into rotor speeds, clamped by the actuator limits, and the truth rotors' allocation turns those
/// into the `applied` controls.
template <class T, class P>
inline void EvaluatePlant(const KernelParams<P>& k, const T* x, const AttitudeTrig<T>& tr,
                          const T* u, T* dx, T* applied, const Exogenous<T>* exo = nullptr) {
  T w_sq[4];
  RotorSpeedsSquared(k, u, w_sq);
  const auto limited = IsSet(k.actuator_limits);
  for (T& w : w_sq) w = Select(limited, Min(Max(w, T(0.0)), T(k.max_rotor_speed_sq)), w);
  // the controls the truth rotors produce at those speeds; exactly the commanded ones when nothing
  // is limited and the controller's mixer matches the rotors
  T allocated[4];
  Allocation(k, w_sq, allocated);
  const auto reallocated = limited || IsSet(k.mixer_mismatch);
  for (int i = 0; i < 4; ++i) applied[i] = Select(reallocated, allocated[i], u[i]);
  T w[4];
  // ϖ = sqrt(max(ϖ², 0)) as a select, so that an autodiff T (ceres::Jet) gets the slope 0, not
  // inf·0, where a rotor is at or below zero speed; the same values for double and Pack
  for (int i = 0; i < 4; ++i) w[i] = Select(w_sq[i] > 0.0, Sqrt(w_sq[i]), T(0.0));
  const T omega_r = Select(IsSet(k.gyro_paper), w[0] + w[1] + w[2] + w[3], w[0] - w[1] + w[2] - w[3]);

  const T* vel = x + kVel;
  const T* rate = x + kRate;
  // translational: m v̇ = U1 R e3 − m g e3 − C_da ‖v‖ v + wind
  const T re3[3] = {tr.cphi * tr.stheta * tr.cpsi + tr.sphi * tr.spsi,
                    tr.cphi * tr.stheta * tr.spsi - tr.sphi * tr.cpsi, tr.cphi * tr.ctheta};
  const T speed = Sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]);
  const T thrust_acc = applied[0] * k.inv_mass;
  for (int i = 0; i < 3; ++i) {
    dx[kPos + i] = vel[i];
    dx[kVel + i] = thrust_acc * re3[i] - k.drag_over_mass * speed * vel[i] + k.wind_accel[i];
  }
  dx[kVel + 2] = dx[kVel + 2] - k.gravity;
  if (exo != nullptr) {
    for (int i = 0; i < 3; ++i) dx[kVel + i] = dx[kVel + i] + exo->force_accel[i];
  }
  // Euler-angle kinematics, eq. (4): Θ̇ = F1 + Λ1 Ω
  const T q_s_r_c = rate[1] * tr.sphi + rate[2] * tr.cphi;
  dx[kAtt + 0] = rate[0] + tr.ttheta * q_s_r_c;
  dx[kAtt + 1] = rate[1] * tr.cphi - rate[2] * tr.sphi;
  dx[kAtt + 2] = q_s_r_c / tr.ctheta;
  // rotational, eq. (4) with τ_uc = J_rz Ω_r (q, −p, 0) (Remark 3)
  T tau[3] = {k.rotor_inertia * omega_r * rate[1] + k.body_torque[0],
              -k.rotor_inertia * omega_r * rate[0] + k.body_torque[1], T(k.body_torque[2])};
  if (exo != nullptr) {
    for (int i = 0; i < 3; ++i) tau[i] = tau[i] + exo->torque[i];
  }
  dx[kRate + 0] = k.coriolis[0] * rate[1] * rate[2] + (applied[1] + tau[0]) * k.inv_inertia[0];
  dx[kRate + 1] = k.coriolis[1] * rate[0] * rate[2] + (applied[2] + tau[1]) * k.inv_inertia[1];
  dx[kRate + 2] = k.coriolis[2] * rate[0] * rate[1] + (applied[3] + tau[2]) * k.inv_inertia[2];
}


/// The controller as it acts on the plant: on the measured state x + noise when `exo` is set (the
/// plant integrates the true x), else on x. Writes U1..U4 and the derivatives of (ϑ̂, θ̂, ζ1, ζ2)
/// into dx[12..24); `tr` is the trigonometry of the true attitude x[6..9).
/// `Law` is the control law (FtbnnLaw here, PidLaw / Se3Law of baselines.h) and `g` its gains.
template <class Math, class Law = FtbnnLaw, class T, class P, class Out>
inline void EvaluateMeasuredController(const KernelParams<P>& k, const T* x, const AttitudeTrig<T>& tr,
                                       const DesiredT<T>& d, const Exogenous<T>* exo, T* dx,
                                       Out& out,
                                       const typename Law::template Params<P>& g = {}) {
  if (exo == nullptr) {
    Law::template Evaluate<Math>(k, g, x, tr, d, dx, out);
    return;
  }
  T xm[kStateSize];
  for (int i = 0; i < 12; ++i) xm[i] = x[i] + exo->noise[i];
  for (int i = 12; i < kStateSize; ++i) xm[i] = x[i];
  Law::template Evaluate<Math>(k, g, xm, AttitudeTrig<T>(xm + kAtt), d, dx, out);
}

/// The controller's own states at t_0, as the simulator sets them: a law with the command filter
/// (ftbnn) starts it at the first command, ζ1 = Θ_d(t_0), ζ2 = 0 (SPEC §4); every other state keeps
/// its initial value. `out` receives the noise-free controller outputs at t_0.
template <class Math, class Law = FtbnnLaw, class T, class P, class Out>
inline void StartControllerStates(const KernelParams<P>& k,
                                  const typename Law::template Params<P>& g, T* x,
                                  const DesiredT<T>& d, T* dx_scratch, Out& out) {
  Law::template Evaluate<Math>(k, g, x, AttitudeTrig<T>(x + kAtt), d, dx_scratch, out);
  if constexpr (Law::kCommandFilter) {
    for (int j = 0; j < 3; ++j) {
      x[kZeta1 + j] = out.att_d[j];
      x[kZeta2 + j] = T(0.0);
    }
  }
}

/// One right-hand side of the continuous closed loop (24 derivatives): the controller, evaluated
/// in every RK4 stage, drives the plant and its own states. `out` receives the controller's
/// outputs, `applied` the controls after actuator limits.
template <class Math, class Law = FtbnnLaw, class T, class P, class Out>
inline void EvaluateClosedLoop(const KernelParams<P>& k, const T* x, const DesiredT<T>& d,
                               const Exogenous<T>* exo, T* dx, Out& out, T* applied,
                               const typename Law::template Params<P>& g = {}) {
  const AttitudeTrig<T> tr(x + kAtt);
  EvaluateMeasuredController<Math, Law>(k, x, tr, d, exo, dx, out, g);
  EvaluatePlant(k, x, tr, out.u, dx, applied, exo);
}

/// The right-hand side between two ticks of the zero-order hold (SPEC §4): the plant under the
/// held U1..U4; the controller states do not flow (dx[12..24) = 0) — they jump by one forward-Euler
/// step at each tick instead (see HoldTick in simulate.cc).
template <class T, class P>
inline void EvaluateHeldPlant(const KernelParams<P>& k, const T* x, const T* held,
                              const Exogenous<T>* exo, T* dx, T* applied) {
  EvaluatePlant(k, x, AttitudeTrig<T>(x + kAtt), held, dx, applied, exo);
  for (int i = kVarthetaHat; i < kStateSize; ++i) dx[i] = T(0.0);
}

}  // namespace ftq
