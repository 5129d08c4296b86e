// T_max of Lemma 4 and every constant (SPEC §5), held to numbers worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ftq/fixed_time_bound.h"
#include "ftq/scenario_io.h"
#include "ftq/verify/bound_report.h"
#include "ftq/yaml_fields.h"

namespace ftq::verify {
namespace {

// The hand values below carry 12+ significant digits; the formulas are a handful of pow calls, so
// agreement to 1e-10 relative is what double arithmetic delivers.
constexpr double kRel = 1e-10;

void ExpectRel(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, kRel * std::fabs(expected)) << what;
}

// Table 1: μ = 1.01, ν = 0.99, every k = 21 or 3 (min k = 3), β = 7, n = 3, η = 0.5.
//   a_μ = (1.02/2.02) · 2^1.01 · 7^1.01 · 3^(−0.01)
//       = 0.504950495 · 2.013911386 · 7.137533958 · 0.989074095 = 7.17904880526
//   c0  = (0.98/1.99) · (1 − 2^(−0.0099)) = 0.492462312 · 0.006838744 = 0.00336778539
//   a_ν = c0 · 2^0.99 · 7^0.99 = 0.00336778539 · 1.986184991 · 6.864408650 = 0.0459209817
//   d0  = (1/1.99)(1 − 2^0.98 + 0.99/1.99 + 2^0.99 · 0.0199/1.99) = −0.228701568790
//   ρ_h = min(2^1.01 · 3 = 6.04173330034, a_μ) = 6.04173330034
//   ρ_l = min(2^0.99 · 3 = 5.958554973, a_ν) = a_ν = 0.0459209817029
//   ρ̃_h = 3^(−0.01) · ρ_h = 5.97572134751
//   T_max = 1/(0.5 · 5.97572134751 · 0.01) + 1/(0.5 · 0.0459209817029 · 0.01)
//         = 33.4687 + 4355.3076 = 4388.77634946 s
TEST(FixedTimeBound, Table1GainsEveryConstant) {
  const Gains g;  // defaults are Table 1
  const FixedTimeBounds b = ComputeFixedTimeBounds(g, 0.5);
  for (const SubsystemBound* s : {&b.attitude, &b.position}) {
    ExpectRel(s->a_mu, 7.17904880525816, "a_mu");
    ExpectRel(s->c0, 0.00336778538989677, "c0");
    ExpectRel(s->a_nu, 0.0459209817028657, "a_nu");
    ExpectRel(s->d0, -0.228701568789974, "d0");
    ExpectRel(s->rho_h, 6.04173330034031, "rho_h");
    ExpectRel(s->rho_l, 0.0459209817028657, "rho_l");
    ExpectRel(s->rho_h_tilde, 5.97572134750794, "rho_h_tilde");
    ExpectRel(s->T_max, 4388.77634946069, "T_max");
    EXPECT_EQ(s->eta, 0.5);
  }
}

// μ = 5/3, ν = 3/5 with the Table 1 gains:
//   a_μ = 0.7 · 14^(5/3) · 3^(−2/3) = 0.7 · 81.3230 · 0.480750 = 27.3672145123
//   c0  = (0.2/1.6)(1 − 2^(−0.24)) = 0.125 · 0.153255 = 0.0191568359547
//   a_ν = c0 · 14^0.6 = 0.0191568359547 · 4.871681 = 0.0933255593740
//   d0  = (1/1.6)(1 − 2^0.2 + 0.6/1.6 + 2^0.6 · 0.64/1.6) = 0.520367669754
//   ρ_h = min(2^(5/3) · 3, a_μ) = 9.52440631181,  ρ_l = a_ν,  ρ̃_h = 3^(−2/3) ρ_h = 4.57885697021
//   T_max = 1/(0.5 · 4.57885697021 · 2/3) + 1/(0.5 · 0.0933255593740 · 0.4) = 0.655 + 53.576
//         = 54.2310763857 s
TEST(FixedTimeBound, MuFiveThirdsNuThreeFifths) {
  Gains g;
  g.mu = 5.0 / 3.0;
  g.nu = 3.0 / 5.0;
  const FixedTimeBounds b = ComputeFixedTimeBounds(g, 0.5);
  for (const SubsystemBound* s : {&b.attitude, &b.position}) {
    ExpectRel(s->a_mu, 27.3672145122509, "a_mu");
    ExpectRel(s->c0, 0.0191568359546841, "c0");
    ExpectRel(s->a_nu, 0.0933255593739878, "a_nu");
    ExpectRel(s->d0, 0.520367669754453, "d0");
    ExpectRel(s->rho_h, 9.5244063118092, "rho_h");
    ExpectRel(s->rho_l, 0.0933255593739878, "rho_l");
    ExpectRel(s->rho_h_tilde, 4.57885697021333, "rho_h_tilde");
    ExpectRel(s->T_max, 54.2310763856825, "T_max");
  }
}

// The subsystems use their own gains: a smaller position gain (min k = 1) and β = 2 change only the
// position bound. By hand (μ = 5/3, ν = 3/5): a_μ = 0.7 · 4^(5/3) · 3^(−2/3) = 3.39195843995,
// a_ν = c0 · 4^0.6 = 0.0440108518962, ρ_h = min(2^(5/3), a_μ) = 3.17480210394,
// ρ̃_h = 1.52628565674, T_max = 1/(0.5 · 1.52628565674 · 2/3) + 1/(0.5 · 0.0440108518962 · 0.4)
// = 115.573900001 s.
TEST(FixedTimeBound, SubsystemsUseTheirOwnGains) {
  Gains g;
  g.mu = 5.0 / 3.0;
  g.nu = 3.0 / 5.0;
  g.lambda22 = {1.0, 3.0, 3.0};
  g.beta_pos = {2.0, 7.0, 7.0};
  const FixedTimeBounds b = ComputeFixedTimeBounds(g, 0.5);
  ExpectRel(b.attitude.T_max, 54.2310763856825, "attitude T_max");
  ExpectRel(b.position.a_mu, 3.39195843995333, "position a_mu");
  ExpectRel(b.position.a_nu, 0.0440108518961874, "position a_nu");
  ExpectRel(b.position.rho_h, 3.1748021039364, "position rho_h");
  ExpectRel(b.position.rho_h_tilde, 1.52628565673778, "position rho_h_tilde");
  ExpectRel(b.position.T_max, 115.573900001233, "position T_max");
}

// Corrected Lemma 4 and T* (SPEC §5a), by hand (Table 1 gains, η = 0.5, ε1 = ε2 = 0.1):
//   ρ̃_h,c = 3^(−0.02) · 6.04173330034 = 0.978270 · 6.04173330034 = 5.91043064100
//   T_max,c = 1/(0.5 · 5.91043064100 · 0.01) + 4355.3076 = 33.8384 + 4355.3076 = 4389.14606857 s
//   C_switching = 3 · 0.1^1.98 · 3 = 9 · 0.0104713 = 0.0942415693246
//   a = 2.95521532050, b = 0.5 · 0.0459209817029 = 0.0229604908514, m = 0.01/0.02 = 1/2
//   T* = π/(0.02 · sin(π/2) · sqrt(a b)) = π/(0.02 · 0.260490) = 603.024181874 s
// μ = 5/3, ν = 3/5: ρ̃_h,c = 3^(−4/3) · 9.52440631181 = 2.20128483260,
//   T_max,c = 1/(0.5 · 2.20128483260 · 2/3) + 53.5757 = 1.3629 + 53.5757 = 54.9387314818 s,
//   C_switching = 9 · 0.1^1.2 = 0.567861610032, a = 1.10064241630, b = 0.0466627796870, m = 3/8,
//   T* = π/((16/15) · sin(3π/8) · a^(3/8) · b^(5/8)) = π/(1.066667 · 0.923880 · 1.036611 · 0.147262)
//      = 20.8824683735 s.
// These are the numbers SPEC §5a quotes (603.0 against 4389.1 s; 20.88 against 54.94 s): T* against
// the corrected T_max, for both subsystems (Table 1 gives them the same gains).
TEST(FixedTimeBound, CorrectedAndTightBoundsByHand) {
  Gains g;
  FixedTimeBounds b = ComputeFixedTimeBounds(g, 0.5);
  for (const SubsystemBound* s : {&b.attitude, &b.position}) {
    ExpectRel(s->rho_h_tilde_corrected, 5.91043064099680, "rho_h_tilde_corrected");
    ExpectRel(s->T_max_corrected, 4389.14606857226, "T_max_corrected");
    ExpectRel(s->C_switching, 0.0942415693245810, "C_switching");
    ExpectRel(s->tight_a, 2.95521532049840, "tight_a");
    ExpectRel(s->tight_b, 0.0229604908514328, "tight_b");
    ExpectRel(s->tight_m, 0.5, "tight_m");
    ExpectRel(s->T_star, 603.024181874166, "T_star");
    EXPECT_EQ(s->Time(BoundKind::kPrinted), s->T_max);
    EXPECT_EQ(s->Time(BoundKind::kCorrected), s->T_max_corrected);
    EXPECT_EQ(s->Time(BoundKind::kTight), s->T_star);
  }
  g.mu = 5.0 / 3.0;
  g.nu = 3.0 / 5.0;
  b = ComputeFixedTimeBounds(g, 0.5);
  for (const SubsystemBound* s : {&b.attitude, &b.position}) {
    ExpectRel(s->rho_h_tilde_corrected, 2.20128483259642, "rho_h_tilde_corrected");
    ExpectRel(s->T_max_corrected, 54.9387314817544, "T_max_corrected");
    ExpectRel(s->C_switching, 0.567861610032174, "C_switching");
    ExpectRel(s->tight_m, 0.375, "tight_m");
    ExpectRel(s->T_star, 20.8824683734738, "T_star");
  }
  // Own gains per subsystem (the case above: min λ = 1, β_pos = 2): ρ̃_h,c = 3^(−4/3) · 3.17480210394
  // = 0.733761610865, T_max,c = 1/(0.5 · 0.733761610865 · 2/3) + 113.5981 = 117.696865289 s,
  // T* = 50.4345115937 s (a = 0.366880805433, b = 0.0220054259481). ε2 = 0.05 changes C_switching
  // only: 9 · 0.05^1.2 = 0.247176122244.
  g.lambda22 = {1.0, 3.0, 3.0};
  g.beta_pos = {2.0, 7.0, 7.0};
  g.eps2 = 0.05;
  b = ComputeFixedTimeBounds(g, 0.5);
  ExpectRel(b.position.T_max_corrected, 117.696865289449, "position T_max_corrected");
  ExpectRel(b.position.T_star, 50.4345115937205, "position T_star");
  ExpectRel(b.position.C_switching, 0.247176122243877, "position C_switching");
  ExpectRel(b.attitude.C_switching, 0.567861610032174, "attitude C_switching");
}

// T* = ∫_0^∞ dV/(a V^μ + b V^ν) against a quadrature of the integral, over random gain sets.
// With V = e^s the integrand is 1/(a e^((μ−1)s) + b e^((ν−1)s)), analytic on the whole line and
// decaying like e^(−(μ−1)s) and e^(−(1−ν)|s|): the trapezoidal rule converges geometrically for
// such integrands, so a step of 1/40 of the smallest decay length and tails cut where the integrand
// is e^(−45) of its peak leave an error far below kQuadratureRel, which only has to cover the
// rounding of summing ~10⁵ terms.
double TrapezoidOverLogV(double a, double b, double mu, double nu) {
  const double centre = std::log(b / a) / (mu - nu);  // a V^(μ−1) = b V^(ν−1): the peak
  const double right = 45.0 / (mu - 1), left = 45.0 / (1 - nu);
  const double h = std::min({1 / (mu - 1), 1 / (1 - nu), 1 / (mu - nu)}) / 40.0;
  const auto f = [&](double s) { return 1 / (a * std::exp((mu - 1) * s) + b * std::exp((nu - 1) * s)); };
  double sum = 0.0;
  const long long lo = static_cast<long long>(-left / h), hi = static_cast<long long>(right / h);
  for (long long k = lo; k <= hi; ++k) sum += f(centre + k * h);
  return sum * h;
}

TEST(FixedTimeBound, TightBoundMatchesQuadratureOverRandomGains) {
  constexpr double kQuadratureRel = 1e-8;
  constexpr int kGainSets = 200;
  std::mt19937_64 rng(20191130);  // fixed seed: the loop is the same every run
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, unit(rng)); };
  for (int i = 0; i < kGainSets; ++i) {
    Gains g;
    g.mu = 1.0 + log_uniform(1e-2, 2.0);
    g.nu = 1.0 - log_uniform(1e-2, 0.49);
    for (Vec3* k : {&g.rho11, &g.rho12, &g.rho21, &g.rho22, &g.lambda11, &g.lambda12, &g.lambda21,
                    &g.lambda22, &g.beta_att, &g.beta_pos}) {
      for (double& x : *k) x = log_uniform(0.05, 200.0);
    }
    const double eta = 0.1 + 0.8 * unit(rng);
    const FixedTimeBounds fb = ComputeFixedTimeBounds(g, eta);
    for (const SubsystemBound* s : {&fb.attitude, &fb.position}) {
      const double q = TrapezoidOverLogV(s->tight_a, s->tight_b, g.mu, g.nu);
      ASSERT_NEAR(s->T_star, q, kQuadratureRel * q) << "set " << i << ": mu " << g.mu << ", nu " << g.nu;
      // Lemma 4's T_max rests on the same a, b (corrected ρ̃_h) and is never below T*.
      EXPECT_LE(s->T_star, s->T_max_corrected * (1 + 1e-12)) << "set " << i;
      EXPECT_GE(s->T_max_corrected, s->T_max * (1 - 1e-12)) << "set " << i;  // 3^(2(1−μ)) ≤ 3^(1−μ)
    }
  }
}

// The property test is not vacuous: a T* off by 1e-6 would fail it.
TEST(FixedTimeBound, QuadratureResolvesARelativeErrorOfOneInAMillion) {
  const double a = 1.1, b = 0.047, mu = 5.0 / 3.0, nu = 0.6, m = (1 - nu) / (mu - nu);
  const double t_star = M_PI / ((mu - nu) * std::sin(M_PI * m) * std::pow(a, m) * std::pow(b, 1 - m));
  const double q = TrapezoidOverLogV(a, b, mu, nu);
  EXPECT_LT(std::fabs(q - t_star), 1e-9 * t_star);
  EXPECT_GT(std::fabs(q - t_star * (1 + 1e-6)), 1e-8 * t_star);
}

TEST(FixedTimeBound, InvalidGainsAreErrorsNotNumbers) {
  Gains g;
  g.mu = 1.0;
  EXPECT_THROW(ComputeFixedTimeBounds(g), std::invalid_argument);
  g = Gains{};
  g.nu = 1.0;
  EXPECT_THROW(ComputeFixedTimeBounds(g), std::invalid_argument);
  g = Gains{};
  g.rho12 = {3.0, 0.0, 3.0};
  EXPECT_THROW(ComputeFixedTimeBounds(g), std::invalid_argument);
  g = Gains{};
  g.beta_pos = {7.0, 7.0, -1.0};
  EXPECT_THROW(ComputeFixedTimeBounds(g), std::invalid_argument);
  EXPECT_THROW(ComputeFixedTimeBounds(Gains{}, 1.0), std::invalid_argument);  // η ∉ (0, 1)
}

TEST(FixedTimeBound, ScenarioFileErrorNamesTheLine) {
  try {
    ParseScenario("gains:\n  mu: 0.9\n", "bad.yaml");
    FAIL() << "mu = 0.9 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "bad.yaml:2");
    EXPECT_NE(std::string(e.what()).find("mu > 1"), std::string::npos) << e.what();
  }
}

TEST(BoundReport, JsonHasEveryKeyPerSubsystem) {
  const nlohmann::json j = FixedTimeBoundsToJson(ComputeFixedTimeBounds(Gains{}));
  for (const char* sub : {"attitude", "position"}) {
    ASSERT_TRUE(j.contains(sub));
    for (const char* key : {"a_mu", "a_nu", "c0", "d0", "rho_h", "rho_l", "rho_h_tilde", "T_max", "eta",
                            "rho_h_tilde_corrected", "C_switching", "T_max_corrected", "tight_a",
                            "tight_b", "tight_m", "T_star"}) {
      EXPECT_TRUE(j[sub].contains(key)) << sub << "." << key;
    }
  }
  EXPECT_NEAR(j["attitude"]["T_max"].get<double>(), 4388.77634946069, 1e-6);
  const std::string table = FormatBoundTable(ComputeFixedTimeBounds(Gains{}));
  EXPECT_NE(table.find("T_max"), std::string::npos);
  EXPECT_NE(table.find("4388.7763"), std::string::npos) << table;
  EXPECT_NE(table.find("4389.14607"), std::string::npos) << table;  // T_max_corrected
  EXPECT_NE(table.find("603.024182"), std::string::npos) << table;  // T_star
  EXPECT_NEAR(j["attitude"]["T_star"].get<double>(), 603.024181874166, 1e-8);
}

// C and the residual radius (SPEC §5) for θ = (1, 1, 1), δ̄ = 0, a = 1 at μ = 5/3, ν = 3/5:
//   C = 3 (0.7 + d0) + 1.5 = 3 · 1.220367669754 + 1.5 = 5.161103009263
//   radius = min((C/(0.5 · 4.57885697021))^(3/5), (C/(0.5 · 0.0933255593740))^(5/3))
//          = min(2.2543^0.6 = 1.62858063748, 110.59^(5/3) = 2548.5) = 1.62858063748
TEST(FixedTimeBound, ResidualConstantAndRadius) {
  Gains g;
  g.mu = 5.0 / 3.0;
  g.nu = 3.0 / 5.0;
  const SubsystemBound b = ComputeFixedTimeBounds(g).attitude;
  const double C = ResidualConstant(b, {1.0, 1.0, 1.0}, 0.0, 1.0, g.mu, g.nu);
  ExpectRel(C, 5.161103009263359, "C");
  const double r = ResidualRadius(b, C, g.mu, g.nu);
  ExpectRel(r, 1.6285806374819547, "radius");
  // Corrected (SPEC §5a): C + C_switching = 5.161103009263 + 0.567861610032 = 5.728964619295, and
  // ρ̃_h,c in the radius: (5.728964619296/(0.5 · 2.201284832596))^(3/5) = 5.205109792664^0.6
  // = 2.690654512787 (the ν-branch, (C/(0.5 ρ_l))^(5/3), is far larger).
  const double Cc = ResidualConstant(b, {1.0, 1.0, 1.0}, 0.0, 1.0, g.mu, g.nu, BoundKind::kCorrected);
  ExpectRel(Cc, 5.161103009263359 + 0.567861610032174, "C corrected");
  ExpectRel(ResidualRadius(b, Cc, g.mu, g.nu, BoundKind::kCorrected), 2.690654512787, "radius corrected");
}

}  // namespace
}  // namespace ftq::verify
