#include "ftq/fixed_time_bound.h"

#include "ftq/format.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <sstream>
#include <string>

namespace ftq {
namespace {


[[noreturn]] void Invalid(const std::string& what, double value, const std::string& rule) {
  throw std::invalid_argument(what + " = " + FormatNumber(value) + " violates " + rule);
}

}  // namespace

SubsystemBound ComputeSubsystemBound(const Vec3& k11, const Vec3& k12, const Vec3& k21,
                                     const Vec3& k22, const Vec3& beta, double mu, double nu,
                                     double eta, int n) {
  if (!(mu > 1.0) || !std::isfinite(mu)) Invalid("mu", mu, "mu > 1");
  if (!(nu > 0.5 && nu < 1.0)) Invalid("nu", nu, "0.5 < nu < 1");
  if (!(eta > 0.0 && eta < 1.0)) Invalid("eta", eta, "0 < eta < 1");
  if (n < 1) Invalid("n", n, "n >= 1 (number of axes)");
  double k_min = INFINITY;
  const char* names[4] = {"k11", "k12", "k21", "k22"};
  const Vec3* gains[4] = {&k11, &k12, &k21, &k22};
  for (int g = 0; g < 4; ++g) {
    for (int i = 0; i < 3; ++i) {
      const double v = (*gains[g])[i];
      if (!(v > 0.0) || !std::isfinite(v)) {
        Invalid(std::string(names[g]) + "[" + std::to_string(i) + "]", v, "gain > 0");
      }
      k_min = std::min(k_min, v);
    }
  }
  double beta_min = INFINITY;
  for (int i = 0; i < 3; ++i) {
    if (!(beta[i] > 0.0) || !std::isfinite(beta[i])) {
      Invalid("beta[" + std::to_string(i) + "]", beta[i], "beta > 0");
    }
    beta_min = std::min(beta_min, beta[i]);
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
  if (!(delta_bar >= 0.0)) Invalid("delta_bar", delta_bar, "delta_bar >= 0");
  if (!(a > 0.0)) Invalid("a", a, "a > 0");
  double c = 1.5 * a + 0.5 * a * delta_bar * delta_bar;
  for (double t : theta) {
    if (!(t >= 0.0)) Invalid("theta", t, "theta = ||W*||^2 >= 0");
    c += ((2 * mu - 1) / (2 * mu)) * std::pow(t, 2 * mu) + b.d0 * std::pow(t, 2 * nu);
  }
  return c;
}

double ResidualRadius(const SubsystemBound& b, double C, double mu, double nu) {
  if (!(C >= 0.0)) Invalid("C", C, "C >= 0");
  return std::min(std::pow(C / ((1 - b.eta) * b.rho_h_tilde), 1 / mu),
                  std::pow(C / ((1 - b.eta) * b.rho_l), 1 / nu));
}

}  // namespace ftq
