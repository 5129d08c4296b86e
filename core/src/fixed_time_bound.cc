#include "ftq/fixed_time_bound.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftq {

SubsystemBound ComputeSubsystemBound(const Vec3& k11, const Vec3& k12, const Vec3& k21,
                                     const Vec3& k22, const Vec3& beta, double mu, double nu,
                                     double eta, int n) {
  if (!(mu > 1.0)) throw std::invalid_argument("mu = " + std::to_string(mu) + " violates mu > 1");
  if (!(nu > 0.5 && nu < 1.0)) {
    throw std::invalid_argument("nu = " + std::to_string(nu) + " violates 0.5 < nu < 1");
  }
  if (!(eta > 0.0 && eta < 1.0)) {
    throw std::invalid_argument("eta = " + std::to_string(eta) + " violates 0 < eta < 1");
  }
  double k_min = INFINITY;
  for (const Vec3* k : {&k11, &k12, &k21, &k22}) {
    for (double v : *k) {
      if (!(v > 0.0)) throw std::invalid_argument("gain " + std::to_string(v) + " violates gain > 0");
      k_min = std::min(k_min, v);
    }
  }
  double beta_min = INFINITY;
  for (double b : beta) {
    if (!(b > 0.0)) throw std::invalid_argument("beta " + std::to_string(b) + " violates beta > 0");
    beta_min = std::min(beta_min, b);
  }
  SubsystemBound r;
  r.eta = eta;
  const double nn = static_cast<double>(n);
  r.a_mu = ((2 * mu - 1) / (2 * mu)) * std::pow(2.0, mu) * std::pow(beta_min, mu) * std::pow(nn, 1 - mu);
  r.c0 = ((2 * nu - 1) / (1 + nu)) * (1 - std::pow(2.0, nu * (nu - 1)));
  r.a_nu = r.c0 * std::pow(2.0, nu) * std::pow(beta_min, nu);
  r.d0 = (1 / (1 + nu)) *
         (1 - std::pow(2.0, 2 * nu - 1) + nu / (1 + nu) + std::pow(2.0, nu) * (1 - nu * nu) / (1 + nu));
  // 2^μ k is increasing in k, so the minimum over components is 2^μ (min k).
  r.rho_h = std::min(std::pow(2.0, mu) * k_min, r.a_mu);
  r.rho_l = std::min(std::pow(2.0, nu) * k_min, r.a_nu);
  r.rho_h_tilde = std::min(std::pow(nn, 1 - mu) * r.rho_h, r.rho_h);
  r.T_max = 1 / (eta * r.rho_h_tilde * (mu - 1)) + 1 / (eta * r.rho_l * (1 - nu));
  return r;
}

FixedTimeBounds ComputeFixedTimeBounds(const Gains& g, double eta) {
  g.Validate();
  return {ComputeSubsystemBound(g.rho11, g.rho12, g.rho21, g.rho22, g.beta_att, g.mu, g.nu, eta),
          ComputeSubsystemBound(g.lambda11, g.lambda12, g.lambda21, g.lambda22, g.beta_pos, g.mu,
                                g.nu, eta)};
}

double ResidualConstant(const SubsystemBound& b, const Vec3& theta, double delta_bar, double a,
                        double mu, double nu) {
  double c = 1.5 * a + 0.5 * a * delta_bar * delta_bar;
  for (double t : theta) {
    c += ((2 * mu - 1) / (2 * mu)) * std::pow(t, 2 * mu) + b.d0 * std::pow(t, 2 * nu);
  }
  return c;
}

double ResidualRadius(const SubsystemBound& b, double C, double mu, double nu) {
  return std::min(std::pow(C / ((1 - b.eta) * b.rho_h_tilde), 1 / mu),
                  std::pow(C / ((1 - b.eta) * b.rho_l), 1 / nu));
}

}  // namespace ftq
