#include "ftq/kernel_params.h"

#include <cmath>

namespace ftq {

KernelParams<double> MakeKernelParams(const PlantParams& pl, const Gains& g,
                                      const ControllerOptions& c, const PlantParams& model) {
  KernelParams<double> k{};
  k.model_mass = model.mass;
  for (int i = 0; i < 3; ++i) k.model_inertia[i] = model.inertia[i];
  k.inv_mass = 1.0 / pl.mass;
  k.gravity = pl.gravity;
  const auto& J = pl.inertia;
  for (int i = 0; i < 3; ++i) k.inv_inertia[i] = 1.0 / J[i];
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
  k.filter_2s = 2.0 * c.filter_bandwidth;
  k.filter_2s2 = 2.0 * c.filter_bandwidth * c.filter_bandwidth;
  return k;
}

}  // namespace ftq
