#include "ftq/fixed_time_bound.h"

#include "ftq/format.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftq {
namespace {

[[noreturn]] void Invalid(const std::string& what, double value, const std::string& rule) {
  throw std::invalid_argument(what + " = " + FormatNumber(value) + " violates " + rule);
}

/// A usable constant: finite and, where it divides or is raised to a power, a normal positive number
/// (a subnormal ρ is 0 in all but name: 1/ρ overflows).
bool Usable(double x) { return std::isfinite(x) && x > 0.0 && std::isnormal(x); }

/// The smallest of some inputs that must each be > 0, and which one it is: `arg` the input
/// (0..3 for k11..k22, 0 for β), `comp` its component.
struct Smallest {
  double value = INFINITY;
  int arg = 0, comp = 0;
};

/// The inputs a constant that is not a number can be traced to: k11..k22 (0..3), then these.
enum Input : int { kBeta = 4, kEpsilon, kMu, kNu };

/// A constant of `r` that is not a finite positive number: what() names it; `input` (Input, or
/// 0..3 for k11..k22) is the input that drives it, `component` that input's component or −1.
struct BoundOverflow : std::invalid_argument {
  BoundOverflow(const std::string& message, int in, int comp = -1)
      : std::invalid_argument(message), input(in), component(comp) {}
  int input, component;
};

constexpr const char* kGainNames[4] = {"k11", "k12", "k21", "k22"};

/// Checks the scalar inputs of Lemma 4: μ > 1, 0.5 < ν < 1, ε > 0, 0 < η < 1, n ≥ 1.
void CheckExponents(double mu, double nu, double epsilon, double eta, int n) {
  if (!(mu > 1.0) || !std::isfinite(mu)) Invalid("mu", mu, "mu > 1");
  if (!(nu > 0.5 && nu < 1.0)) Invalid("nu", nu, "0.5 < nu < 1");
  if (!(epsilon > 0.0) || !std::isfinite(epsilon)) Invalid("epsilon", epsilon, "epsilon > 0");
  if (!(eta > 0.0 && eta < 1.0)) Invalid("eta", eta, "0 < eta < 1");
  if (n < 1) Invalid("n", n, "n >= 1 (number of axes)");
}

/// min over every component of `inputs` (k11..k22: SPEC §5, all four gains enter ρ_h and ρ_l; or
/// β), after checking each is a finite number > 0 ("k12[1] = 0 violates gain > 0").
template <int N>
Smallest SmallestOf(const Vec3* const (&inputs)[N], const char* const (&names)[N], const char* rule) {
  Smallest m;
  for (int g = 0; g < N; ++g) {
    for (int i = 0; i < 3; ++i) {
      const double v = (*inputs[g])[i];
      if (!(v > 0.0) || !std::isfinite(v)) {
        Invalid(std::string(names[g]) + "[" + std::to_string(i) + "]", v, rule);
      }
      if (v < m.value) m.value = v, m.arg = g, m.comp = i;
    }
  }
  return m;
}

/// SPEC §5, Lemma 4 as printed with eqs. (35)–(41): a_μ, c0, a_ν, d0, ρ_h, ρ_l, ρ̃_h and
///   T_max = 1/(η ρ̃_h (μ−1)) + 1/(η ρ_l (1−ν)).
void PrintedLemma4(double k_min, double beta_min, double mu, double nu, double eta, double nn,
                   SubsystemBound& r) {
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
}

/// SPEC §5a, corrected Lemma 4: Lemma 6 twice (n = 3 axes, then the three terms of V),
///   ρ̃_h,c = 3^(2(1−μ)) ρ_h,  T_max,c = 1/(η ρ̃_h,c (μ−1)) + 1/(η ρ_l (1−ν)),
/// and C_switching = Σ_j ε^(2ν) k12_j, the term of eq. (22) the printed C omits.
void CorrectedLemma4(const Vec3& k12, double mu, double nu, double epsilon, double eta,
                     SubsystemBound& r) {
  r.rho_h_tilde_corrected = std::pow(3.0, 2 * (1 - mu)) * r.rho_h;
  r.T_max_corrected =
      1 / (eta * r.rho_h_tilde_corrected * (mu - 1)) + 1 / (eta * r.rho_l * (1 - nu));
  for (double k : k12) r.C_switching += std::pow(epsilon, 2 * nu) * k;  // eq. (22): e1 ε^(2ν) ρ12
}

/// SPEC §5a, least upper bound of V̇ ≤ −a V^μ − b V^ν with a = η ρ̃_h,c, b = η ρ_l:
///   T* = π / ((μ−ν) sin(π m) a^m b^(1−m)),  m = (1−ν)/(μ−ν).
void TightBound(double mu, double nu, double eta, SubsystemBound& r) {
  r.tight_a = eta * r.rho_h_tilde_corrected;
  r.tight_b = eta * r.rho_l;
  r.tight_m = (1 - nu) / (mu - nu);
  r.T_star = M_PI / ((mu - nu) * std::sin(M_PI * r.tight_m) * std::pow(r.tight_a, r.tight_m) *
                     std::pow(r.tight_b, 1 - r.tight_m));
}

/// A bound that is not a finite positive number is an error, never an output (issue 10, part 3):
/// throws BoundOverflow naming the first such constant of `r` and the input that drives it (the
/// branch of the minimum that set ρ_h or ρ_l).
void CheckFinite(const SubsystemBound& r, const Smallest& k, const Smallest& beta, double mu,
                 double nu, double epsilon, double nn) {
  const auto fail = [&](const char* constant, double value, bool low_branch) {
    const std::string msg = std::string(constant) + " = " + FormatNumber(value) +
                            " is not a finite positive number (mu = " + FormatNumber(mu) +
                            ", nu = " + FormatNumber(nu) + ", min gain = " + FormatNumber(k.value) +
                            ", min beta = " + FormatNumber(beta.value) + ")";
    const double rate = low_branch ? r.a_nu : r.a_mu;
    const double gain = (low_branch ? std::pow(2.0, nu) : std::pow(2.0, mu)) * k.value;
    if (low_branch && !Usable(r.c0)) throw BoundOverflow(msg, kNu);
    if (!std::isnormal(std::pow(2.0, mu)) || !std::isnormal(std::pow(nn, 1 - mu))) {
      throw BoundOverflow(msg, kMu);
    }
    if (gain <= rate && Usable(rate)) throw BoundOverflow(msg, k.arg, k.comp);
    throw BoundOverflow(msg, kBeta, beta.comp);
  };
  const struct {
    const char* name;
    double value;
    bool low;
  } checks[] = {{"rho_h", r.rho_h, false},
                {"rho_l", r.rho_l, true},
                {"rho_h_tilde", r.rho_h_tilde, false},
                {"rho_h_tilde_corrected", r.rho_h_tilde_corrected, false},
                {"T_max", r.T_max, r.rho_l <= r.rho_h_tilde},
                {"T_max_corrected", r.T_max_corrected, r.rho_l <= r.rho_h_tilde_corrected},
                {"tight_a", r.tight_a, false},
                {"tight_b", r.tight_b, true},
                {"T_star", r.T_star, r.rho_l <= r.rho_h_tilde_corrected}};
  for (const auto& c : checks) {
    if (!Usable(c.value)) fail(c.name, c.value, c.low);
  }
  if (!std::isfinite(r.C_switching)) {
    const std::string msg = "C_switching = " + FormatNumber(r.C_switching) +
                            " is not a finite number (epsilon = " + FormatNumber(epsilon) + ")";
    throw BoundOverflow(msg, std::isfinite(std::pow(epsilon, 2 * nu)) ? 1 : kEpsilon);
  }
}

}  // namespace

const char* BoundKindName(BoundKind k) { return kBoundKindNames[static_cast<int>(k)]; }

double SubsystemBound::Time(BoundKind k) const {
  switch (k) {
    case BoundKind::kPrinted: return T_max;
    case BoundKind::kCorrected: return T_max_corrected;
    case BoundKind::kTight: return T_star;
  }
  return T_max;
}

double SubsystemBound::RhoHTilde(BoundKind k) const {
  return k == BoundKind::kPrinted ? rho_h_tilde : rho_h_tilde_corrected;
}

SubsystemBound ComputeSubsystemBound(const Vec3& k11, const Vec3& k12, const Vec3& k21,
                                     const Vec3& k22, const Vec3& beta, double mu, double nu,
                                     double epsilon, double eta, int n) {
  CheckExponents(mu, nu, epsilon, eta, n);
  const Smallest k_min = SmallestOf({&k11, &k12, &k21, &k22}, kGainNames, "gain > 0");
  const Smallest beta_min = SmallestOf({&beta}, {"beta"}, "beta > 0");
  const double nn = static_cast<double>(n);
  SubsystemBound r;
  r.eta = eta;
  PrintedLemma4(k_min.value, beta_min.value, mu, nu, eta, nn, r);
  CorrectedLemma4(k12, mu, nu, epsilon, eta, r);
  TightBound(mu, nu, eta, r);
  CheckFinite(r, k_min, beta_min, mu, nu, epsilon, nn);
  return r;
}

std::string NoBoundReason(ControllerType type, const Gains& gains) {
  if (type != ControllerType::kFtbnn) {
    return std::string("controller.type = ") + kControllerTypeNames[static_cast<int>(type)] +
           " has no fixed-time bound (SPEC §7: only ftbnn has a T_max)";
  }
  if (gains.linear_ablation()) {
    return "gains.mu = gains.nu = 1 is the linear ablation (SPEC §7, simulation only): it has no "
           "fixed-time bound (Lemma 4 needs mu > 1 > nu)";
  }
  return "";
}

FixedTimeBounds ComputeFixedTimeBounds(const Gains& g, double eta) {
  g.Validate();
  if (g.linear_ablation()) throw FieldError("gains.mu", NoBoundReason(ControllerType::kFtbnn, g));
  struct Keys {
    const char* k[4];
    const char* beta;
    const char* epsilon;
  };
  static constexpr Keys kAttitude{{"rho11", "rho12", "rho21", "rho22"}, "beta_att", "eps1"};
  static constexpr Keys kPosition{{"lambda11", "lambda12", "lambda21", "lambda22"}, "beta_pos", "eps2"};
  const auto one = [&](const Keys& keys, const Vec3& k11, const Vec3& k12, const Vec3& k21,
                       const Vec3& k22, const Vec3& beta, double epsilon) {
    try {
      return ComputeSubsystemBound(k11, k12, k21, k22, beta, g.mu, g.nu, epsilon, eta);
    } catch (const BoundOverflow& e) {
      // Name the scenario key that drives the overflow, with its value.
      const Vec3* vectors[5] = {&k11, &k12, &k21, &k22, &beta};
      const char* const key[8] = {keys.k[0], keys.k[1], keys.k[2], keys.k[3],
                                  keys.beta, keys.epsilon, "mu", "nu"};
      const double scalar[3] = {epsilon, g.mu, g.nu};
      const double value = e.input <= kBeta ? (*vectors[e.input])[std::max(e.component, 0)]
                                            : scalar[e.input - kEpsilon];
      const std::string path = std::string("gains.") + key[e.input];
      const std::string comp =
          e.component >= 0 ? " (component " + std::to_string(e.component) + ")" : "";
      throw FieldError(path, path + " = " + FormatNumber(value) + comp +
                                 ": the fixed-time bound of the " +
                                 (&keys == &kAttitude ? "attitude" : "position") +
                                 " subsystem is not a number (too small or too large for a double): " + e.what());
    }
  };
  return {one(kAttitude, g.rho11, g.rho12, g.rho21, g.rho22, g.beta_att, g.eps1),
          one(kPosition, g.lambda11, g.lambda12, g.lambda21, g.lambda22, g.beta_pos, g.eps2)};
}

double ResidualConstant(const SubsystemBound& b, const Vec3& theta, double delta_bar, double a,
                        double mu, double nu, BoundKind kind) {
  if (!(delta_bar >= 0.0)) Invalid("delta_bar", delta_bar, "delta_bar >= 0");
  if (!(a > 0.0)) Invalid("a", a, "a > 0");
  double c = 1.5 * a + 0.5 * a * delta_bar * delta_bar;
  for (double t : theta) {
    if (!(t >= 0.0)) Invalid("theta", t, "theta = ||W*||^2 >= 0");
    c += ((2 * mu - 1) / (2 * mu)) * std::pow(t, 2 * mu) + b.d0 * std::pow(t, 2 * nu);
  }
  if (kind != BoundKind::kPrinted) c += b.C_switching;  // SPEC §5a: the term of (22)
  return c;
}

double ResidualRadius(const SubsystemBound& b, double C, double mu, double nu, BoundKind kind) {
  if (!(C >= 0.0)) Invalid("C", C, "C >= 0");
  return std::min(std::pow(C / ((1 - b.eta) * b.RhoHTilde(kind)), 1 / mu),
                  std::pow(C / ((1 - b.eta) * b.rho_l), 1 / nu));
}

}  // namespace ftq
