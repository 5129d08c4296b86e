// The truth model of SPEC §2 against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace ftq {
namespace {

using test::IntegratePlant;
using test::PlantKernel;
using test::State;

// RK4 integrates polynomials of degree ≤ 4 exactly; what remains is rounding over ~10^3 steps.
constexpr double kRoundingTol = 1e-10;

TEST(Plant, HoverEquilibriumHasZeroDerivative) {
  PlantParams p;
  const auto k = PlantKernel(p);
  State x{};
  x[kPos + 2] = 3.0;
  const double u[4] = {p.mass * p.gravity, 0, 0, 0};
  State dx{};
  double applied[4];
  EvaluatePlant(k, x.data(), AttitudeTrig<double>(x.data() + kAtt), u, dx.data(), applied);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(dx[i], 0.0, 1e-15) << "state " << i;
  // and it stays there for 10 s
  const State x_end = IntegratePlant(k, x, u, 10.0, 1e-3);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(x_end[i], x[i], 1e-12) << "state " << i;
}

TEST(Plant, FreeFallWithoutDragIsParabolic) {
  PlantParams p;
  p.drag_coefficient = 0.0;
  State x{};
  x[kVel + 0] = 2.0;  // thrown sideways
  const double u[4] = {0, 0, 0, 0};
  const double t = 1.5;
  const State x_end = IntegratePlant(PlantKernel(p), x, u, t, 1e-3);
  EXPECT_NEAR(x_end[kPos + 2], -0.5 * p.gravity * t * t, kRoundingTol);
  EXPECT_NEAR(x_end[kVel + 2], -p.gravity * t, kRoundingTol);
  EXPECT_NEAR(x_end[kPos + 0], 2.0 * t, kRoundingTol);
}

TEST(Plant, FreeFallWithQuadraticDragApproachesTerminalVelocity) {
  // m v̇ = −m g + C v² (falling): v(t) = −v_T tanh(g t / v_T), v_T = sqrt(m g / C).
  PlantParams p;
  p.drag_coefficient = 0.05;  // a large drag so the tanh shape is visible within 3 s
  const double vt = std::sqrt(p.mass * p.gravity / p.drag_coefficient);
  const double u[4] = {0, 0, 0, 0};
  const double t = 3.0;
  const State x_end = IntegratePlant(PlantKernel(p), State{}, u, t, 1e-3);
  // RK4 global error O(dt⁴) on a smooth tanh: far below 1e-9 at dt = 1 ms.
  EXPECT_NEAR(x_end[kVel + 2], -vt * std::tanh(p.gravity * t / vt), 1e-9);
  EXPECT_NEAR(x_end[kPos + 2], -vt * vt / p.gravity * std::log(std::cosh(p.gravity * t / vt)), 1e-9);
}

TEST(Plant, ConstantRollTorqueGivesUniformAngularAcceleration) {
  PlantParams p;
  p.rotor_inertia = 0.0;  // no gyroscopic coupling, so the closed form is exact
  const double torque = 2e-3;
  const double u[4] = {0, torque, 0, 0};
  const double t = 0.8;
  const State x_end = IntegratePlant(PlantKernel(p), State{}, u, t, 1e-3);
  const double alpha = torque / p.inertia[0];
  EXPECT_NEAR(x_end[kRate + 0], alpha * t, kRoundingTol);
  EXPECT_NEAR(x_end[kAtt + 0], 0.5 * alpha * t * t, kRoundingTol);
  EXPECT_NEAR(x_end[kAtt + 1], 0.0, 1e-15);
  EXPECT_NEAR(x_end[kRate + 1], 0.0, 1e-15);
}

/// World-from-body rotation for ZYX Euler angles (columns: body axes in the world frame).
std::array<std::array<double, 3>, 3> Rotation(double phi, double theta, double psi) {
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta),
               cp = std::cos(psi), sp = std::sin(psi);
  return {{{ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp},
           {ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp},
           {-st, sf * ct, cf * ct}}};
}

TEST(Plant, TorqueFreeRotationConservesEnergyAndAngularMomentum) {
  PlantParams p;
  p.rotor_inertia = 0.0;
  p.inertia = {4e-3, 5e-3, 7e-3};  // asymmetric, so the motion is not trivial
  State x{};
  x[kRate + 0] = 0.4;
  x[kRate + 1] = -0.3;
  x[kRate + 2] = 1.2;
  const double u[4] = {0, 0, 0, 0};
  auto invariants = [&](const State& s, double& energy, std::array<double, 3>& h_world) {
    const double* w = s.data() + kRate;
    energy = 0.5 * (p.inertia[0] * w[0] * w[0] + p.inertia[1] * w[1] * w[1] + p.inertia[2] * w[2] * w[2]);
    const auto r = Rotation(s[kAtt], s[kAtt + 1], s[kAtt + 2]);
    const double h_body[3] = {p.inertia[0] * w[0], p.inertia[1] * w[1], p.inertia[2] * w[2]};
    for (int i = 0; i < 3; ++i) h_world[i] = r[i][0] * h_body[0] + r[i][1] * h_body[1] + r[i][2] * h_body[2];
  };
  double e0, e1;
  std::array<double, 3> h0, h1;
  invariants(x, e0, h0);
  const State x_end = IntegratePlant(PlantKernel(p), x, u, 2.0, 1e-4);
  invariants(x_end, e1, h1);
  ASSERT_LT(std::fabs(x_end[kAtt + 1]), 1.2) << "stay clear of the Euler singularity";
  // RK4 at dt = 0.1 ms over 2 s: truncation ~1e-13 relative.
  constexpr double kConservationTol = 1e-10;
  EXPECT_NEAR(e1 / e0, 1.0, kConservationTol);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(h1[i], h0[i], kConservationTol * std::fabs(e0 + 1.0)) << i;
  EXPECT_GT(std::fabs(x_end[kAtt + 2]), 0.5) << "the body actually rotated";
}

TEST(Plant, RotorMappingOfEq46MatchesHandValuesAndRoundTrips) {
  PlantParams p;
  const auto k = PlantKernel(p);
  const double u[4] = {5.2, 0.03, -0.02, 0.001};
  double w_sq[4];
  RotorSpeedsSquared(k, u, w_sq);
  const double ct = p.thrust_coefficient, cq = p.torque_coefficient, l = p.arm_length;
  EXPECT_DOUBLE_EQ(w_sq[0], u[0] / (4 * ct) - u[2] / (2 * l * ct) + u[3] / (4 * cq));
  EXPECT_DOUBLE_EQ(w_sq[1], u[0] / (4 * ct) + u[1] / (2 * l * ct) - u[3] / (4 * cq));
  EXPECT_DOUBLE_EQ(w_sq[2], u[0] / (4 * ct) + u[2] / (2 * l * ct) + u[3] / (4 * cq));
  EXPECT_DOUBLE_EQ(w_sq[3], u[0] / (4 * ct) - u[1] / (2 * l * ct) - u[3] / (4 * cq));
  double back[4];
  Allocation(k, w_sq, back);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], u[i], 1e-12 * (1 + std::fabs(u[i]))) << i;
}

TEST(Plant, ActuatorLimitsClampRotorSpeedsAndApplyTheirControls) {
  PlantParams p;
  p.actuator_limits = true;
  p.max_rotor_speed = 200.0;
  const auto k = PlantKernel(p);
  State x{};
  // a hover-sized thrust with a large roll torque: rotor 4 would need a negative ϖ², rotor 2 > max
  const double u[4] = {4.9, 0.5, 0, 0};
  State dx{};
  double applied[4];
  EvaluatePlant(k, x.data(), AttitudeTrig<double>(x.data() + kAtt), u, dx.data(), applied);
  double w_sq[4];
  RotorSpeedsSquared(k, u, w_sq);
  ASSERT_LT(w_sq[3], 0.0);
  ASSERT_GT(w_sq[1], p.max_rotor_speed * p.max_rotor_speed);
  double clamped[4];
  for (int i = 0; i < 4; ++i) clamped[i] = std::clamp(w_sq[i], 0.0, p.max_rotor_speed * p.max_rotor_speed);
  double expected[4];
  Allocation(k, clamped, expected);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(applied[i], expected[i]) << i;
  EXPECT_LT(applied[1], u[1]);
  // and the roll acceleration is the one of the applied torque
  EXPECT_NEAR(dx[kRate], applied[1] / p.inertia[0], 1e-12);
}

TEST(Plant, GyroscopicTorqueUsesSignedRotorSumByDefault) {
  PlantParams p;
  State x{};
  x[kRate + 0] = 0.5;  // rolling
  const double u[4] = {p.mass * p.gravity, 0, 0, 0};
  auto pitch_accel = [&](GyroModel g) {
    p.gyro = g;
    const auto k = PlantKernel(p);
    State dx{};
    double applied[4];
    EvaluatePlant(k, x.data(), AttitudeTrig<double>(x.data() + kAtt), u, dx.data(), applied);
    return dx[kRate + 1];
  };
  // Hover: all rotors equal, ϖ1 − ϖ2 + ϖ3 − ϖ4 = 0, so no gyroscopic torque...
  EXPECT_NEAR(pitch_accel(GyroModel::kSigned), 0.0, 1e-12);
  // ...while the printed unsigned sum gives τ_y = −J_rz Σϖ p.
  const double w = std::sqrt(p.mass * p.gravity / (4 * p.thrust_coefficient));
  EXPECT_NEAR(pitch_accel(GyroModel::kPaper), -p.rotor_inertia * 4 * w * 0.5 / p.inertia[1], 1e-9);
}

}  // namespace
}  // namespace ftq

namespace ftq {
namespace {

TEST(Plant, RotorCoefficientMismatchReachesThePlantThroughTheMixer) {
  // The controller mixes with its model's C_T; truth rotors 10 % stronger give 10 % more thrust.
  PlantParams truth, model;
  truth.thrust_coefficient = 1.1 * model.thrust_coefficient;
  const auto k = MakeKernelParams(truth, Gains{}, ControllerOptions{}, model);
  test::State x{};
  const double u[4] = {4.9, 0.0, 0.0, 0.0};
  test::State dx{};
  double applied[4];
  EvaluatePlant(k, x.data(), AttitudeTrig<double>(x.data() + kAtt), u, dx.data(), applied);
  EXPECT_NEAR(applied[0], 1.1 * u[0], 1e-12);
  // equal coefficients apply the commanded controls bit for bit
  const auto same = MakeKernelParams(model, Gains{}, ControllerOptions{}, model);
  EvaluatePlant(same, x.data(), AttitudeTrig<double>(x.data() + kAtt), u, dx.data(), applied);
  EXPECT_EQ(applied[0], u[0]);
}

}  // namespace
}  // namespace ftq
