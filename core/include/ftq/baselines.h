// The baseline controllers of SPEC §7, written once for any scalar-like type T (double on the
// reference path, Pack<L> on the batched path), in the idiom of closed_loop.h: no branch on data,
// Select where a choice depends on a lane.
//
// Both laws read the same plant model (KernelParams: the controller's mass and inertia, g, the
// thrust-direction safeguard) and fill the same ControlOutput as the FTBNN law, so the simulator's
// divergence checks, metrics and recording treat every type alike.
//
// Closed-loop state: the 24-number layout of closed_loop.h is kept for every type. Slots [12, 24)
// are the controller's own states, and what they mean depends on the type:
//   ftbnn  [12,15) ϑ̂   [15,18) θ̂   [18,21) ζ1   [21,24) ζ2           (SPEC §4)
//   pid    [12,15) ∫(x_d − p) dt   [15,18) ∫(Θ_d − Θ) dt   [18,24) unused (derivative 0)
//   se3    [12,24) unused (derivative 0)
// Keeping one size means one block, one RK4, one result record and one replay format for all types;
// the unused slots cost 6 (pid) or 12 (se3) multiply-adds per RK4 stage, which is noise next to
// the law itself (bench/RESULTS.md).
//
//   pid   Ũ = ẍ_d + K_p (x_d − p) + K_d (ẋ_d − v) + K_i ∫(x_d − p) dt,
//         then the safeguard and eq. (3) exactly as for ftbnn (U1, φ_d, θ_d), and per axis j
//         U_j = J_j [ k_p,j (Θ_d,j − Θ_j) − k_d,j Ω_j + k_i,j ∫(Θ_d,j − Θ_j) dt ], yaw error wrapped.
//
//   se3   e_x = p − x_d, e_v = v − ẋ_d, F = −k_x e_x − k_v e_v + m g e3 + m ẍ_d (safeguard applied
//         to F/m − g e3), b3d = F/‖F‖, U1 = F·(R e3); b1c = (cos ψ_d, sin ψ_d, 0),
//         b2d = b3d × b1c/‖b3d × b1c‖, R_d = [b2d × b3d, b2d, b3d];
//         e_R = ½ (R_dᵀR − RᵀR_d)^∨, e_Ω = Ω (Ω_d = 0); (U2, U3, U4) = −k_R e_R − k_Ω e_Ω + Ω × JΩ.
//         R = Rz(ψ) Ry(θ) Rx(φ) (ZYX), whose third column is R e3 of SPEC §2. The reported desired
//         angles Θ_d are the ZYX angles of R_d (what the attitude loop tracks), so Z1 = Θ − Θ_d is
//         comparable with the other types; ψ_d of R_d equals the trajectory's yaw only when b3d is
//         vertical.
#pragma once

#include <cmath>

#include "ftq/closed_loop.h"
#include "ftq/params.h"

namespace ftq {

/// Controller states of the pid law inside the 24-number state (see above).
enum PidStateIndex : int { kPidPosIntegral = 12, kPidAttIntegral = 15 };

/// Lane `lane` of a law's gains as the kernel consumes them (Law::Params<P>, P = Pack<L> or double)
/// from its gain block of the scenario (PidGains, Se3Gains), through the law's field list.
template <class Law, class P, class Gains>
void SetLawLane(typename Law::template Params<P>& dst, int lane, const Gains& g) {
  Law::ForEachField(dst, g, [lane](P* d, const auto& src) {
    for (int i = 0; i < 3; ++i) LaneRef(d[i], lane) = src[i];
  });
}
template <class Law, class Gains>
typename Law::template Params<double> MakeLawParams(const Gains& g) {
  typename Law::template Params<double> k{};
  SetLawLane<Law, double>(k, 0, g);
  return k;
}

/// atan2(y, x) from Atan without a branch: atan(y/x), plus ±π where x < 0 (sign of y). x = 0 gives
/// atan(±inf) = ±π/2; x = y = 0 is NaN, which the simulator reports as non-finite.
template <class T>
inline T Atan2(const T& y, const T& x) {
  const T base = Atan(y / x);
  return base + Select(x < 0.0, CopySign(T(M_PI), y), T(0.0));
}

/// The cascaded PID of SPEC §7 as a policy of the block runner (see FtbnnLaw in closed_loop.h).
struct PidLaw {
  static constexpr ControllerType kType = ControllerType::kPid;
  static constexpr bool kCommandFilter = false;
  /// One P per axis and gain.
  template <class P>
  struct Params {
    P kp_pos[3], kd_pos[3], ki_pos[3];
    P kp_att[3], kd_att[3], ki_att[3];
  };
  /// Every gain field once (lane fill and construction): f(field of a, field of b).
  template <class A, class B, class F>
  static void ForEachField(A& a, B& b, F&& f) {
    f(a.kp_pos, b.kp_pos);
    f(a.kd_pos, b.kd_pos);
    f(a.ki_pos, b.ki_pos);
    f(a.kp_att, b.kp_att);
    f(a.kd_att, b.kd_att);
    f(a.ki_att, b.ki_att);
  }
  /// Writes U1..U4 (out.u), ξ1 = p − x_d, Z1 = Θ − Θ_d (yaw wrapped), Θ_d, and the integrator
  /// derivatives into dx[12..24) (unused slots 0).
  template <class Math, class T, class P>
  static void Evaluate(const KernelParams<P>& k, const Params<P>& g, const T* x,
                       const AttitudeTrig<T>&, const DesiredT<T>& d, T* dx, ControlOutput<T>& out) {
    // position: Ũ = ẍ_d + K_p (x_d − p) + K_d (ẋ_d − v) + K_i ∫(x_d − p) dt
    T ut[3];
    for (int i = 0; i < 3; ++i) {
      const T e = d.p[i] - x[kPos + i];
      out.xi1[i] = -e;
      ut[i] = d.a[i] + g.kp_pos[i] * e + g.kd_pos[i] * (d.v[i] - x[kVel + i]) +
              g.ki_pos[i] * x[kPidPosIntegral + i];
      dx[kPidPosIntegral + i] = e;
    }
    // the safeguard and eq. (3), as for ftbnn
    ThrustAndDesiredAngles(k, ut, d.yaw, out);
    // attitude: U_j = J_j [k_p,j (Θ_d,j − Θ_j) − k_d,j Ω_j + k_i,j ∫(Θ_d,j − Θ_j) dt]
    AttitudeError(x + kAtt, out.att_d, out.z1);
    for (int j = 0; j < 3; ++j) {
      const T e = -out.z1[j];
      out.u[1 + j] = k.model_inertia[j] * (g.kp_att[j] * e - g.kd_att[j] * x[kRate + j] +
                                           g.ki_att[j] * x[kPidAttIntegral + j]);
      dx[kPidAttIntegral + j] = e;
    }
    for (int i = kZeta1; i < kStateSize; ++i) dx[i] = T(0.0);
  }
};

/// The geometric SE(3) tracking controller of SPEC §7 (Lee, Leok, McClamroch, CDC 2010), z up, as
/// a policy of the block runner.
struct Se3Law {
  static constexpr ControllerType kType = ControllerType::kSe3;
  static constexpr bool kCommandFilter = false;
  template <class P>
  struct Params {
    P kx[3], kv[3], kr[3], komega[3];
  };
  template <class A, class B, class F>
  static void ForEachField(A& a, B& b, F&& f) {
    f(a.kx, b.kx);
    f(a.kv, b.kv);
    f(a.kr, b.kr);
    f(a.komega, b.komega);
  }
  /// `tr` is the trigonometry of the (measured) attitude x[6..9). Writes U1..U4, ξ1 = e_x,
  /// Z1 = Θ − Θ_d(R_d) (yaw wrapped), Θ_d = ZYX angles of R_d, and dx[12..24) = 0.
  template <class Math, class T, class P>
  static void Evaluate(const KernelParams<P>& k, const Params<P>& g, const T* x,
                       const AttitudeTrig<T>& tr, const DesiredT<T>& d, T* dx, ControlOutput<T>& out) {
    // F/m − g e3 = (−k_x e_x − k_v e_v)/m + ẍ_d, the commanded acceleration the safeguard acts on
    T ut[3];
    const T inv_m = 1.0 / T(k.model_mass);
    for (int i = 0; i < 3; ++i) {
      const T ex = x[kPos + i] - d.p[i];
      const T ev = x[kVel + i] - d.v[i];
      out.xi1[i] = ex;
      ut[i] = (-g.kx[i] * ex - g.kv[i] * ev) * inv_m + d.a[i];
    }
    const T uz_g = ThrustSafeguard(k, ut);
    const T f[3] = {k.model_mass * ut[0], k.model_mass * ut[1], k.model_mass * uz_g};  // F
    // R = Rz(ψ) Ry(θ) Rx(φ), columns r1, r2, r3 (r3 = R e3 of SPEC §2)
    const T r1[3] = {tr.cpsi * tr.ctheta, tr.spsi * tr.ctheta, -tr.stheta};
    const T r2[3] = {tr.cpsi * tr.stheta * tr.sphi - tr.spsi * tr.cphi,
                     tr.spsi * tr.stheta * tr.sphi + tr.cpsi * tr.cphi, tr.ctheta * tr.sphi};
    const T r3[3] = {tr.cpsi * tr.stheta * tr.cphi + tr.spsi * tr.sphi,
                     tr.spsi * tr.stheta * tr.cphi - tr.cpsi * tr.sphi, tr.ctheta * tr.cphi};
    out.u[0] = f[0] * r3[0] + f[1] * r3[1] + f[2] * r3[2];  // U1 = F·(R e3)
    // desired frame: b3d = F/‖F‖, b2d = b3d × b1c/‖·‖, b1d = b2d × b3d
    const T inv_f = 1.0 / Sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    const T b3[3] = {f[0] * inv_f, f[1] * inv_f, f[2] * inv_f};
    T s_yaw, c_yaw;
    SinCos(d.yaw, s_yaw, c_yaw);
    // b3d × (cψd, sψd, 0)
    const T c[3] = {-b3[2] * s_yaw, b3[2] * c_yaw, b3[0] * s_yaw - b3[1] * c_yaw};
    const T inv_c = 1.0 / Sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const T b2[3] = {c[0] * inv_c, c[1] * inv_c, c[2] * inv_c};
    const T b1[3] = {b2[1] * b3[2] - b2[2] * b3[1], b2[2] * b3[0] - b2[0] * b3[2],
                     b2[0] * b3[1] - b2[1] * b3[0]};
    // e_R = ½ (M − Mᵀ)^∨ with M = R_dᵀR, M_ab = (column a of R_d)·(column b of R);
    // (S)^∨ = (S_32, S_13, S_21) for a skew-symmetric S
    const auto dot = [](const T* a, const T* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    const T e_r[3] = {0.5 * (dot(b3, r2) - dot(b2, r3)), 0.5 * (dot(b1, r3) - dot(b3, r1)),
                      0.5 * (dot(b2, r1) - dot(b1, r2))};
    // (U2, U3, U4) = −k_R e_R − k_Ω Ω + Ω × JΩ (the model's J)
    const T* w = x + kRate;
    const T jw[3] = {k.model_inertia[0] * w[0], k.model_inertia[1] * w[1], k.model_inertia[2] * w[2]};
    const T gyro[3] = {w[1] * jw[2] - w[2] * jw[1], w[2] * jw[0] - w[0] * jw[2],
                       w[0] * jw[1] - w[1] * jw[0]};
    for (int j = 0; j < 3; ++j) out.u[1 + j] = -g.kr[j] * e_r[j] - g.komega[j] * w[j] + gyro[j];
    // Θ_d: ZYX angles of R_d = [b1d, b2d, b3d]: φ = atan2(R32, R33), θ = −asin(R31), ψ = atan2(R21, R11)
    out.att_d[0] = Atan2(b2[2], b3[2]);
    out.att_d[1] = -Asin(Min(Max(b1[2], T(-1.0)), T(1.0)));
    out.att_d[2] = Atan2(b1[1], b1[0]);
    out.asin_ok = T(1.0);  // no arcsin of eq. (3); a degenerate F shows as a non-finite control
    AttitudeError(x + kAtt, out.att_d, out.z1);
    for (int i = kVarthetaHat; i < kStateSize; ++i) dx[i] = T(0.0);
  }
};

}  // namespace ftq
