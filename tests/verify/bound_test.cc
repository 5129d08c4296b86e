// T_max of Lemma 4 and every constant (SPEC §5), held to numbers worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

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
    for (const char* key : {"a_mu", "a_nu", "c0", "d0", "rho_h", "rho_l", "rho_h_tilde", "T_max", "eta"}) {
      EXPECT_TRUE(j[sub].contains(key)) << sub << "." << key;
    }
  }
  EXPECT_NEAR(j["attitude"]["T_max"].get<double>(), 4388.77634946069, 1e-6);
  const std::string table = FormatBoundTable(ComputeFixedTimeBounds(Gains{}));
  EXPECT_NE(table.find("T_max"), std::string::npos);
  EXPECT_NE(table.find("4388.7763"), std::string::npos) << table;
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
}

}  // namespace
}  // namespace ftq::verify
