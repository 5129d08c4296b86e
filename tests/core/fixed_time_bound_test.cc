// Input checks of the Lemma 4 calculator (its values are tested against hand computations in
// tests/verify/bound_test.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "ftq/fixed_time_bound.h"

namespace ftq {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(FixedTimeBound, InvalidInputsAreErrorsNamingTheValue) {
  const Vec3 k{21, 21, 21}, b{7, 7, 7};
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, {3, 0, 3}, k, k, b, 1.01, 0.99, 0.1); }),
            "k12[1] = 0 violates gain > 0");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, b, 1.0, 0.99, 0.1); }), "mu = 1 violates mu > 1");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, b, 1.01, 0.4, 0.1); }), "nu = 0.4 violates 0.5 < nu < 1");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, b, 1.01, 0.99, 0.1, 1.0); }), "eta = 1 violates 0 < eta < 1");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, {7, -1, 7}, 1.01, 0.99, 0.1); }),
            "beta[1] = -1 violates beta > 0");
  Gains g;
  g.rho12 = {3, 3, -2};
  EXPECT_NE(ErrorOf([&] { ComputeFixedTimeBounds(g); }).find("gains.rho12"), std::string::npos);
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, b, 1.01, 0.99, 0.0); }),
            "epsilon = 0 violates epsilon > 0");
  const SubsystemBound s = ComputeSubsystemBound(k, k, k, k, b, 1.01, 0.99, 0.1);
  EXPECT_NE(ErrorOf([&] { ResidualConstant(s, {1, -1, 1}, 0.1, 1.0, 1.01, 0.99); }), "");
  EXPECT_NE(ErrorOf([&] { ResidualRadius(s, -1.0, 1.01, 0.99); }), "");
  EXPECT_GT(ResidualRadius(s, ResidualConstant(s, {1, 1, 1}, 0.1, 1.0, 1.01, 0.99), 1.01, 0.99), 0.0);
}

// Gains whose bound under- or overflows are errors naming the scenario key and its value, never an
// inf, NaN or 0 in a report (issue 10, part 3).
TEST(FixedTimeBound, OverflowIsAnErrorNamingTheKey) {
  struct Case {
    const char* key;
    std::function<void(Gains&)> set;
  };
  const Case cases[] = {
      {"gains.beta_att", [](Gains& g) { g.beta_att = {7, 1e-320, 7}; }},   // a_mu, a_nu subnormal
      {"gains.beta_pos", [](Gains& g) { g.beta_pos = {1e-307, 7, 7}; }},  // (1e-307)^1.01 is subnormal
      {"gains.rho12", [](Gains& g) { g.rho12 = {3, 3, 1e-320}; }},        // ρ_h subnormal
      {"gains.lambda21", [](Gains& g) { g.lambda21 = {1e-310, 21, 21}; }},
      {"gains.beta_att", [](Gains& g) {  // everything huge: ρ_h = inf, T_max = 0
         g.beta_att = {1e308, 1e308, 1e308};
         g.rho11 = g.rho12 = g.rho21 = g.rho22 = {1e308, 1e308, 1e308};
       }},
  };
  for (const Case& c : cases) {
    Gains g;
    c.set(g);
    try {
      ComputeFixedTimeBounds(g);
      ADD_FAILURE() << c.key << ": no error";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.path(), c.key) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a"), std::string::npos) << e.what();
    }
  }
  // Small but normal gains give a large, finite bound: no false alarm.
  Gains g;
  g.beta_att = {1e-3, 1e-3, 1e-3};
  const FixedTimeBounds b = ComputeFixedTimeBounds(g);
  EXPECT_TRUE(std::isfinite(b.attitude.T_max) && b.attitude.T_max > 1e4);
}

}  // namespace
}  // namespace ftq
