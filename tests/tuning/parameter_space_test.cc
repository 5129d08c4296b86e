// The unit-box mapping of the free parameters, per-axis names and the ties.
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/random.h"
#include "ftq/tuning/parameter_space.h"
#include "ftq/yaml_fields.h"
#include "test_util.h"

namespace ftq::tuning {
namespace {

using testing::Parse;

/// ToUnit(ToValues(u)) = u up to the rounding of one exp/log pair.
constexpr double kRoundTripTol = 1e-12;

TEST(GainRef, ParsesAllAxesOneAxisAndScalars) {
  const auto all = GainRef::Parse("rho11");
  ASSERT_TRUE(all);
  EXPECT_TRUE(all->vector);
  EXPECT_EQ(all->axis, -1);
  const auto one = GainRef::Parse("lambda22[2]");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->field, "lambda22");
  EXPECT_EQ(one->axis, 2);
  const auto mu = GainRef::Parse("mu");
  ASSERT_TRUE(mu);
  EXPECT_FALSE(mu->vector);
  for (const char* bad : {"rho13", "rho11[", "rho11[x]", "rho11[3]", "rho11[0]x", "a[0]", ""}) {
    EXPECT_FALSE(GainRef::Parse(bad)) << bad;
  }
  EXPECT_TRUE(all->Overlaps(*GainRef::Parse("rho11[1]")));
  EXPECT_FALSE(GainRef::Parse("rho11[0]")->Overlaps(*GainRef::Parse("rho11[1]")));
  EXPECT_EQ(GainNames().size(), 16u);
}

TEST(GainRef, SetsOneAxisOrAll) {
  CandidateGains c;
  GainRef::Parse("lambda21")->Set(c, 5.0);
  EXPECT_EQ(c.gains.lambda21, (Vec3{5, 5, 5}));
  GainRef::Parse("lambda21[1]")->Set(c, 7.0);
  EXPECT_EQ(c.gains.lambda21, (Vec3{5, 7, 5}));
  GainRef::Parse("a_tilde")->Set(c, 2.5);
  EXPECT_EQ(c.gains.a_tilde, 2.5);
  EXPECT_EQ(GainRef::Parse("lambda21[1]")->Get(c), 7.0);
}

TEST(GainRef, BaselineGainsAreFoundInTheirOwnBlock) {
  EXPECT_EQ(GainRef::Parse("rho11")->type, ControllerType::kFtbnn);
  const auto kp = GainRef::Parse("kp_att[2]");
  ASSERT_TRUE(kp);
  EXPECT_EQ(kp->type, ControllerType::kPid);
  EXPECT_EQ(GainRef::Parse("komega")->type, ControllerType::kSe3);
  CandidateGains c;
  kp->Set(c, 80.0);
  GainRef::Parse("kx")->Set(c, 3.0);
  EXPECT_EQ(c.pid.kp_att, (Vec3{400, 400, 80}));
  EXPECT_EQ(c.se3.kx, (Vec3{3, 3, 3}));
  EXPECT_EQ(c.gains.rho11, Gains{}.rho11);  // the other blocks are untouched
  EXPECT_EQ(GainNames(ControllerType::kPid).size(), 6u);
  EXPECT_EQ(GainNames(ControllerType::kSe3).size(), 4u);
}

TEST(ParameterSpace, ParametersMustBelongToTheScenariosControllerType) {
  const TuningSpec spec = testing::Parse("parameters:\n  kp_pos: {lower: 1, upper: 10}\n");
  const ParameterSpace pid(spec, CandidateGains{}, ControllerType::kPid);
  EXPECT_EQ(pid.ToGains({6.0}).pid.kp_pos, (Vec3{6, 6, 6}));
  try {
    ParameterSpace ftbnn(spec, CandidateGains{}, ControllerType::kFtbnn);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.tuning.yaml:2: parameters = 'kp_pos' violates a gain of the "
                                         "scenario's controller.type = ftbnn (its gains: rho11,"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("); kp_pos is a gain of controller.type = pid"), std::string::npos)
        << e.what();
  }
}

TEST(ParameterSpace, UnitBoxRoundTripsOnBothScales) {
  const TuningSpec spec = Parse(
      "parameters:\n  rho11: {lower: 0.5, upper: 200, scale: log}\n"
      "  mu: {lower: 1.001, upper: 1.5, scale: linear}\n");
  const ParameterSpace space(spec, Gains{});
  Rng rng(11, 0);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<double> u{rng.Uniform(), rng.Uniform()};
    const std::vector<double> v = space.ToValues(u);
    EXPECT_GE(v[0], 0.5);
    EXPECT_LE(v[0], 200.0);
    const std::vector<double> back = space.ToUnit(v);
    EXPECT_NEAR(back[0], u[0], kRoundTripTol);
    EXPECT_NEAR(back[1], u[1], kRoundTripTol);
  }
  // The ends map to the bounds exactly; the log scale puts the geometric mean in the middle.
  EXPECT_EQ(space.ToValues(std::vector<double>{0, 0}), (std::vector<double>{0.5, 1.001}));
  EXPECT_EQ(space.ToValues(std::vector<double>{1, 1}), (std::vector<double>{200, 1.5}));
  EXPECT_NEAR(space.ToValues(std::vector<double>{0.5, 0.5})[0], 10.0, 1e-12);
  // Outside the box is clamped.
  EXPECT_EQ(space.ToValues(std::vector<double>{-0.1, 1.3}), (std::vector<double>{0.5, 1.5}));
}

TEST(ParameterSpace, StartsFromTheScenarioOrTheGivenInitial) {
  const TuningSpec spec = Parse(
      "parameters:\n  rho11: {lower: 1, upper: 100}\n  lambda12[1]: {lower: 1, upper: 10, initial: 4}\n");
  const ParameterSpace space(spec, Gains{});
  EXPECT_EQ(space.initial_values(), (std::vector<double>{21, 4}));
  const Gains g = space.ToGains({30, 6}).gains;
  EXPECT_EQ(g.rho11, (Vec3{30, 30, 30}));
  EXPECT_EQ(g.lambda12, (Vec3{3, 6, 3}));
  EXPECT_EQ(g.rho21, Gains{}.rho21);  // not free: the scenario's
}

TEST(ParameterSpace, RejectsAStartOutsideTheBoundsOrUnequalAxes) {
  const TuningSpec spec = Parse("parameters:\n  rho11: {lower: 30, upper: 100}\n");
  try {
    ParameterSpace space(spec, Gains{});
    FAIL() << "start 21 outside [30, 100] accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "test.tuning.yaml:2: parameters.rho11.initial = 21 (the scenario's) violates "
                           "lower <= initial <= upper, [30, 100]: widen the bounds or give initial");
  }
  Gains uneven;
  uneven.rho11 = {20, 21, 22};
  const TuningSpec all_axes = Parse("parameters:\n  rho11: {lower: 1, upper: 100}\n");
  try {
    ParameterSpace space(all_axes, uneven);
    FAIL() << "unequal axes accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "test.tuning.yaml:2: parameters.rho11.initial = (none; the scenario's three axes: "
                           "20, 21, 22) violates one start value for the three axes: give initial, or free "
                           "the axes one by one (rho11[0], ...)");
  }
}

TEST(ParameterSpace, TiesAttitudeToPositionAndNuToMu) {
  const TuningSpec spec = Parse(
      "ties: {attitude_equals_position: true, nu_is_inverse_mu: true}\n"
      "parameters:\n  rho21: {lower: 1, upper: 100}\n  beta_att: {lower: 1, upper: 100}\n"
      "  mu: {lower: 1.01, upper: 1.5, scale: linear}\n");
  Gains base;
  base.lambda11 = {9, 9, 9};  // overwritten by the tie with ρ11
  const ParameterSpace space(spec, base);
  const Gains g = space.ToGains({40, 12, 1.25}).gains;
  EXPECT_EQ(g.rho21, (Vec3{40, 40, 40}));
  EXPECT_EQ(g.lambda21, g.rho21);
  EXPECT_EQ(g.lambda11, g.rho11);
  EXPECT_EQ(g.beta_pos, (Vec3{12, 12, 12}));
  EXPECT_EQ(g.eps2, g.eps1);
  EXPECT_EQ(g.a_tilde, g.a);
  EXPECT_EQ(g.nu, 1.0 / 1.25);
}

}  // namespace
}  // namespace ftq::tuning
