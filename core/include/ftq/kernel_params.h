// The parameters of the closed loop as its equations consume them (closed_loop.h), and the one
// field list through which every lane of a batched block is filled.
#pragma once

#include <type_traits>

#include "ftq/pack.h"
#include "ftq/params.h"

namespace ftq {

/// Parameters as the equations consume them: every field a P (double, or one value per lane), with
/// the constants of the control law precomputed (MakeKernelParams). Flags are 1.0 / 0.0.
/// Every field is listed once in ForEachKernelField below; lanes are filled through that list.
template <class P>
struct KernelParams {
  // plant (SPEC §2)
  P inv_mass, gravity;
  P inv_inertia[3];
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
  P filter_2s, filter_2s2;  ///< 2s, 2s² of the command filter (Remark 3)
};

/// `model` is the plant the controller was designed for (mass and inertia enter eqs. (3), (31));
/// the truth model integrated is `plant`.
KernelParams<double> MakeKernelParams(const PlantParams& plant, const Gains& gains,
                                      const ControllerOptions& controller, const PlantParams& model);

/// Calls f(field) for every number of `k` (each element of a per-axis array), in declaration
/// order: the one list of KernelParams' fields. K is KernelParams<P> or const KernelParams<P>.
template <class K, class F>
constexpr void ForEachKernelField(K& k, F&& f) {
  const auto one = [&](auto& v) {
    if constexpr (std::is_array_v<std::remove_reference_t<decltype(v)>>) {
      for (auto& e : v) f(e);
    } else {
      f(v);
    }
  };
  const auto all = [&](auto&... v) { (one(v), ...); };
  all(k.inv_mass, k.gravity, k.inv_inertia, k.coriolis, k.rotor_inertia, k.inv_4ct, k.inv_2lct, k.inv_4cq,
      k.thrust_coefficient, k.arm_ct, k.torque_coefficient, k.mixer_mismatch, k.drag_over_mass, k.gyro_paper,
      k.actuator_limits, k.max_rotor_speed_sq, k.wind_accel, k.body_torque, k.model_mass, k.model_inertia,
      k.rho11, k.rho12, k.rho21, k.rho22, k.lambda11, k.lambda12, k.lambda21, k.lambda22, k.beta_att,
      k.beta_pos, k.exp_mu, k.exp_nu, k.eps1, k.eps2, k.att_beta1, k.att_beta2, k.pos_beta1, k.pos_beta2,
      k.inv_2a, k.inv_2a_tilde, k.norm_switching, k.network, k.safeguard, k.kappa_g, k.tan_tilt_max,
      k.filter_2s, k.filter_2s2);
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
