// The parameters of the closed loop as its equations consume them (closed_loop.h), and the one
// field list through which every lane of a batched block is filled.
#pragma once

#include "ftq/pack.h"
#include "ftq/params.h"

namespace ftq {

/// Parameters as the equations consume them: every field a P (double, or one value per lane), with
/// the constants of the control law precomputed (MakeKernelParams). Flags are 1.0 / 0.0.
/// Every field is listed once in ForEachKernelField below; lanes are filled through that list.
template <class P>
struct KernelParams {
  // plant (SPEC §2)
  P mass, inv_mass, gravity;
  P inertia[3], inv_inertia[3];
  P coriolis[3];  ///< ((Jy − Jz)/Jx, (Jz − Jx)/Jy, (Jx − Jy)/Jz), eq. (4)
  P rotor_inertia;
  P inv_4ct, inv_2lct, inv_4cq;  ///< the mixer, eq. (46), with the controller model's C_T, l, C_Q
  P thrust_coefficient, arm_ct, torque_coefficient;  ///< the truth rotors' C_T, l C_T, C_Q
  P mixer_mismatch;  ///< flag: the model's C_T, C_Q or l differ from the truth's
  P drag_over_mass;
  P gyro_paper;       ///< flag: Ω_r = Σϖi instead of ϖ1 − ϖ2 + ϖ3 − ϖ4
  P actuator_limits;  ///< flag
  P max_rotor_speed_sq;
  P wind_accel[3];      ///< wind force / m
  P body_torque[3];
  // what the controller believes of the plant (the nominal model; differs under uncertainty)
  P model_mass, model_inertia[3];
  // controller (SPEC §4)
  P rho11[3], rho12[3], rho21[3], rho22[3];
  P lambda11[3], lambda12[3], lambda21[3], lambda22[3];
  P beta_att[3], beta_pos[3];
  P exp_mu, exp_nu;  ///< 2μ − 1 and 2ν − 1
  P eps1, eps2;
  P att_beta1[3], att_beta2[3];  ///< β̄1, β̄2 of eq. (19) per attitude axis
  P pos_beta1[3], pos_beta2[3];  ///< β̃1, β̃2 of eq. (43) per position axis
  P inv_2a, inv_2a_tilde;
  P norm_switching;  ///< flag
  P network;         ///< flag: 0 = the `network: off` ablation (‖S‖² terms and ϑ̂, θ̂ dropped, SPEC §7)
  P safeguard;       ///< flag
  P kappa_g;         ///< κ g
  P tan_tilt_max;
  P filter_s, filter_2s, filter_2s2;
};

/// `model` is the plant the controller was designed for (mass and inertia enter eqs. (3), (31));
/// the truth model integrated is `plant`.
KernelParams<double> MakeKernelParams(const PlantParams& plant, const Gains& gains,
                                      const ControllerOptions& controller, const PlantParams& model);

/// Calls f(field) for every number of `k` (each element of a per-axis array), in declaration
/// order: the one list of KernelParams' fields. K is KernelParams<P> or const KernelParams<P>.
template <class K, class F>
constexpr void ForEachKernelField(K& k, F&& f) {
  f(k.mass);
  f(k.inv_mass);
  f(k.gravity);
  for (auto& v : k.inertia) f(v);
  for (auto& v : k.inv_inertia) f(v);
  for (auto& v : k.coriolis) f(v);
  f(k.rotor_inertia);
  f(k.inv_4ct);
  f(k.inv_2lct);
  f(k.inv_4cq);
  f(k.thrust_coefficient);
  f(k.arm_ct);
  f(k.torque_coefficient);
  f(k.mixer_mismatch);
  f(k.drag_over_mass);
  f(k.gyro_paper);
  f(k.actuator_limits);
  f(k.max_rotor_speed_sq);
  for (auto& v : k.wind_accel) f(v);
  for (auto& v : k.body_torque) f(v);
  f(k.model_mass);
  for (auto& v : k.model_inertia) f(v);
  for (auto& v : k.rho11) f(v);
  for (auto& v : k.rho12) f(v);
  for (auto& v : k.rho21) f(v);
  for (auto& v : k.rho22) f(v);
  for (auto& v : k.lambda11) f(v);
  for (auto& v : k.lambda12) f(v);
  for (auto& v : k.lambda21) f(v);
  for (auto& v : k.lambda22) f(v);
  for (auto& v : k.beta_att) f(v);
  for (auto& v : k.beta_pos) f(v);
  f(k.exp_mu);
  f(k.exp_nu);
  f(k.eps1);
  f(k.eps2);
  for (auto& v : k.att_beta1) f(v);
  for (auto& v : k.att_beta2) f(v);
  for (auto& v : k.pos_beta1) f(v);
  for (auto& v : k.pos_beta2) f(v);
  f(k.inv_2a);
  f(k.inv_2a_tilde);
  f(k.norm_switching);
  f(k.network);
  f(k.safeguard);
  f(k.kappa_g);
  f(k.tan_tilt_max);
  f(k.filter_s);
  f(k.filter_2s);
  f(k.filter_2s2);
}

/// Number of fields ForEachKernelField visits.
constexpr int KernelFieldCount() {
  KernelParams<double> k{};
  int n = 0;
  ForEachKernelField(k, [&](double&) { ++n; });
  return n;
}
static_assert(KernelFieldCount() * sizeof(double) == sizeof(KernelParams<double>),
              "a field of KernelParams is missing from ForEachKernelField");

/// Lane `lane` of a batched parameter set (P = Pack<L>, or double for lane 0) from one instance's.
template <class P>
void SetKernelLane(KernelParams<P>& dst, int lane, const KernelParams<double>& src) {
  double values[KernelFieldCount()];
  int n = 0;
  ForEachKernelField(src, [&](const double& v) { values[n++] = v; });
  n = 0;
  ForEachKernelField(dst, [&](P& v) { LaneRef(v, lane) = values[n++]; });
}

}  // namespace ftq
