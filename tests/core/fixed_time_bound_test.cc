// Input checks of the Lemma 4 calculator (its values are tested against hand computations in
// tests/verify/bound_test.cc).
#include <gtest/gtest.h>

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
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, {3, 0, 3}, k, k, b, 1.01, 0.99); }),
            "k12[1] = 0 violates gain > 0");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, b, 1.0, 0.99); }), "mu = 1 violates mu > 1");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, b, 1.01, 0.4); }), "nu = 0.4 violates 0.5 < nu < 1");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, b, 1.01, 0.99, 1.0); }), "eta = 1 violates 0 < eta < 1");
  EXPECT_EQ(ErrorOf([&] { ComputeSubsystemBound(k, k, k, k, {7, -1, 7}, 1.01, 0.99); }),
            "beta[1] = -1 violates beta > 0");
  Gains g;
  g.rho12 = {3, 3, -2};
  EXPECT_NE(ErrorOf([&] { ComputeFixedTimeBounds(g); }).find("gains.rho12"), std::string::npos);
  const SubsystemBound s = ComputeSubsystemBound(k, k, k, k, b, 1.01, 0.99);
  EXPECT_NE(ErrorOf([&] { ResidualConstant(s, {1, -1, 1}, 0.1, 1.0, 1.01, 0.99); }), "");
  EXPECT_NE(ErrorOf([&] { ResidualRadius(s, -1.0, 1.01, 0.99); }), "");
  EXPECT_GT(ResidualRadius(s, ResidualConstant(s, {1, 1, 1}, 0.1, 1.0, 1.01, 0.99), 1.01, 0.99), 0.0);
}

}  // namespace
}  // namespace ftq
