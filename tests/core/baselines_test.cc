// The baseline laws of SPEC §7, term by term on hand-computed states, and their lane-parallel
// evaluation against the scalar one.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "ftq/baselines.h"
#include "ftq/random.h"
#include "test_util.h"

namespace ftq {
namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
Mat3 Transpose(const Mat3& a) {
  Mat3 t{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = a[j][i];
  return t;
}
/// R = Rz(ψ) Ry(θ) Rx(φ), built from the three elementary rotations (not from closed-form entries).
Mat3 Zyx(double phi, double theta, double psi) {
  const Mat3 rx{{{1, 0, 0}, {0, std::cos(phi), -std::sin(phi)}, {0, std::sin(phi), std::cos(phi)}}};
  const Mat3 ry{{{std::cos(theta), 0, std::sin(theta)}, {0, 1, 0}, {-std::sin(theta), 0, std::cos(theta)}}};
  const Mat3 rz{{{std::cos(psi), -std::sin(psi), 0}, {std::sin(psi), std::cos(psi), 0}, {0, 0, 1}}};
  return Mul(rz, Mul(ry, rx));
}
std::array<double, 3> Cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
std::array<double, 3> Normalised(const std::array<double, 3>& a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// equation-level agreement: a handful of roundings on O(1)..O(10) values
constexpr double kTol = 1e-12;

struct Case {
  PlantParams plant;
  ControllerOptions options;
  KernelParams<double> k;
  test::State x{}, dx{};
  DesiredT<double> d{{0, 0, 0}, {0, 0, 0}, 0.0, {0, 0, 0}};
  ControlOutput<double> out{};
  Case() { options.safeguard = false; Remake(); }
  void Remake() { k = MakeKernelParams(plant, Gains{}, options, plant); }
  void Pid(const PidGains& g) {
    PidLaw::Evaluate<ReferenceMath>(k, MakeLawParams<PidLaw>(g), x.data(),
                                    AttitudeTrig<double>(x.data() + kAtt), d, dx.data(), out);
  }
  void Se3(const Se3Gains& g) {
    Se3Law::Evaluate<ReferenceMath>(k, MakeLawParams<Se3Law>(g), x.data(),
                                    AttitudeTrig<double>(x.data() + kAtt), d, dx.data(), out);
  }
};

TEST(Pid, HoverAtTheSetpointCommandsWeightAndNothingElse) {
  Case c;
  c.options.safeguard = true;
  c.Remake();
  c.dx.fill(1.0);
  c.Pid(PidGains{});
  EXPECT_DOUBLE_EQ(c.out.u[0], c.plant.mass * c.plant.gravity);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(c.out.u[i], 0.0);
  for (int i = 12; i < 24; ++i) EXPECT_EQ(c.dx[i], 0.0) << i;
  for (int j = 0; j < 3; ++j) EXPECT_EQ(c.out.att_d[j], 0.0);
  EXPECT_EQ(c.out.asin_ok, 1.0);
}

TEST(Pid, MatchesSpecSevenTermByTerm) {
  Case c;
  PidGains g;
  g.kp_pos = {2.0, 3.0, 5.0};
  g.kd_pos = {1.5, 2.5, 0.5};
  g.ki_pos = {0.2, 0.3, 0.4};
  g.kp_att = {100.0, 150.0, 50.0};
  g.kd_att = {10.0, 12.0, 7.0};
  g.ki_att = {1.0, 2.0, 3.0};
  const double p[3] = {0.3, -0.2, 1.1}, v[3] = {0.1, 0.4, -0.3};
  const double att[3] = {0.05, -0.04, 3.1}, w[3] = {0.2, -0.1, 0.3};
  const double ip[3] = {0.5, -0.6, 0.7}, ia[3] = {-0.01, 0.02, 0.03};
  for (int i = 0; i < 3; ++i) {
    c.x[kPos + i] = p[i];
    c.x[kVel + i] = v[i];
    c.x[kAtt + i] = att[i];
    c.x[kRate + i] = w[i];
    c.x[kPidPosIntegral + i] = ip[i];
    c.x[kPidAttIntegral + i] = ia[i];
  }
  c.d = {{0.1, 0.2, 1.0}, {0.3, -0.1, 0.2}, -3.0, {}};  // ψ_d = −3: the yaw error wraps
  c.d.a[0] = 0.4;
  c.d.a[1] = -0.5;
  c.d.a[2] = 0.6;
  c.Pid(g);
  double ut[3];
  for (int i = 0; i < 3; ++i) {
    ut[i] = c.d.a[i] + g.kp_pos[i] * (c.d.p[i] - p[i]) + g.kd_pos[i] * (c.d.v[i] - v[i]) +
            g.ki_pos[i] * ip[i];
    EXPECT_NEAR(c.dx[kPidPosIntegral + i], c.d.p[i] - p[i], kTol);
    EXPECT_NEAR(c.out.xi1[i], p[i] - c.d.p[i], kTol);
  }
  // eq. (3), safeguard off
  const double m = c.plant.mass, gr = c.plant.gravity;
  const double u1 = m * std::sqrt(ut[0] * ut[0] + ut[1] * ut[1] + (ut[2] + gr) * (ut[2] + gr));
  const double phi_d = std::asin(m * (ut[0] * std::sin(-3.0) - ut[1] * std::cos(-3.0)) / u1);
  const double theta_d = std::atan((ut[0] * std::cos(-3.0) + ut[1] * std::sin(-3.0)) / (ut[2] + gr));
  EXPECT_NEAR(c.out.u[0], u1, kTol);
  EXPECT_NEAR(c.out.att_d[0], phi_d, kTol);
  EXPECT_NEAR(c.out.att_d[1], theta_d, kTol);
  EXPECT_EQ(c.out.att_d[2], -3.0);
  // attitude: yaw error 3.1 − (−3) = 6.1 rad wraps to 6.1 − 2π
  const double e_att[3] = {phi_d - att[0], theta_d - att[1], -(6.1 - 2 * M_PI)};
  for (int j = 0; j < 3; ++j) {
    const double uj = c.plant.inertia[j] * (g.kp_att[j] * e_att[j] - g.kd_att[j] * w[j] + g.ki_att[j] * ia[j]);
    EXPECT_NEAR(c.out.u[1 + j], uj, kTol) << j;
    EXPECT_NEAR(c.dx[kPidAttIntegral + j], e_att[j], kTol) << j;
    EXPECT_NEAR(c.out.z1[j], -e_att[j], kTol) << j;
  }
  for (int i = 18; i < 24; ++i) EXPECT_EQ(c.dx[i], 0.0);
}

TEST(Se3, HoverAtTheSetpointCommandsWeightAndNothingElse) {
  Case c;
  c.options.safeguard = true;
  c.Remake();
  c.dx.fill(1.0);
  c.Se3(Se3Gains{});
  EXPECT_DOUBLE_EQ(c.out.u[0], c.plant.mass * c.plant.gravity);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(c.out.u[i], 0.0);
  for (int i = 12; i < 24; ++i) EXPECT_EQ(c.dx[i], 0.0);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(c.out.att_d[j], 0.0);
}

TEST(Se3, AttitudeErrorOfAPureRollIsItsSine) {
  // R_d = I (hover), R = Rx(φ): R_dᵀR − RᵀR_d = 2 sin φ [e1]×, so e_R = (sin φ, 0, 0)
  Case c;
  Se3Gains g;
  g.kr = {2.0, 3.0, 4.0};
  g.komega = {0.1, 0.2, 0.3};
  const double phi = 0.7;
  c.x[kAtt] = phi;
  // F along e3 exactly: zero position and velocity errors, ẍ_d = 0
  c.Se3(g);
  EXPECT_NEAR(c.out.u[1], -g.kr[0] * std::sin(phi), kTol);
  EXPECT_NEAR(c.out.u[2], 0.0, kTol);
  EXPECT_NEAR(c.out.u[3], 0.0, kTol);
  EXPECT_NEAR(c.out.u[0], c.plant.mass * c.plant.gravity * std::cos(phi), kTol);  // F·(R e3)
  EXPECT_NEAR(c.out.z1[0], phi, kTol);
}

TEST(Se3, MatchesSpecSevenTermByTerm) {
  Case c;
  Se3Gains g;
  g.kx = {2.0, 3.0, 4.0};
  g.kv = {1.0, 1.5, 2.0};
  g.kr = {1.5, 1.7, 0.9};
  g.komega = {0.11, 0.13, 0.07};
  const double p[3] = {0.4, -0.3, 2.0}, v[3] = {-0.2, 0.5, 0.1};
  const double att[3] = {0.2, -0.3, 0.5}, w[3] = {0.4, -0.7, 0.9};
  for (int i = 0; i < 3; ++i) {
    c.x[kPos + i] = p[i];
    c.x[kVel + i] = v[i];
    c.x[kAtt + i] = att[i];
    c.x[kRate + i] = w[i];
  }
  c.d = {{0.1, 0.2, 1.5}, {0.3, -0.1, 0.2}, 0.8, {}};
  c.d.a[0] = 0.4;
  c.d.a[1] = -0.5;
  c.d.a[2] = 0.6;
  c.Se3(g);
  // SPEC §7 with plain matrices
  const double m = c.plant.mass, gr = c.plant.gravity;
  std::array<double, 3> f;
  for (int i = 0; i < 3; ++i) {
    f[i] = -g.kx[i] * (p[i] - c.d.p[i]) - g.kv[i] * (v[i] - c.d.v[i]) + m * c.d.a[i];
  }
  f[2] += m * gr;
  const Mat3 r = Zyx(att[0], att[1], att[2]);
  EXPECT_NEAR(c.out.u[0], f[0] * r[0][2] + f[1] * r[1][2] + f[2] * r[2][2], kTol);  // F·(R e3)
  const auto b3 = Normalised(f);
  const auto b2 = Normalised(Cross(b3, {std::cos(0.8), std::sin(0.8), 0.0}));
  const auto b1 = Cross(b2, b3);
  Mat3 rd{};
  for (int i = 0; i < 3; ++i) {
    rd[i][0] = b1[i];
    rd[i][1] = b2[i];
    rd[i][2] = b3[i];
  }
  const Mat3 a = Mul(Transpose(rd), r), bt = Mul(Transpose(r), rd);
  Mat3 s{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s[i][j] = 0.5 * (a[i][j] - bt[i][j]);
  const double e_r[3] = {s[2][1], s[0][2], s[1][0]};  // vee
  const double jw[3] = {c.plant.inertia[0] * w[0], c.plant.inertia[1] * w[1], c.plant.inertia[2] * w[2]};
  const auto gyro = Cross({w[0], w[1], w[2]}, {jw[0], jw[1], jw[2]});
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(c.out.u[1 + j], -g.kr[j] * e_r[j] - g.komega[j] * w[j] + gyro[j], kTol) << j;
    EXPECT_NEAR(c.out.xi1[j], p[j] - c.d.p[j], kTol);
  }
  // reported desired angles are the ZYX angles of R_d: rebuilding R_d from them gives R_d back
  const Mat3 back = Zyx(c.out.att_d[0], c.out.att_d[1], c.out.att_d[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(back[i][j], rd[i][j], kTol) << i << j;
  for (int i = 12; i < 24; ++i) EXPECT_EQ(c.dx[i], 0.0);
}

TEST(Se3, SafeguardActsOnTheCommandedAcceleration) {
  // far above the target and falling: F_z/m − g would be < −g without the safeguard
  Case c;
  c.options.safeguard = true;
  c.Remake();
  c.x[kPos + 0] = 3.0;
  c.x[kPos + 2] = 6.0;
  c.x[kVel + 2] = 2.0;
  Se3Gains g;
  c.Se3(g);
  const double tilt = std::acos(std::cos(c.out.att_d[0]) * std::cos(c.out.att_d[1]));
  EXPECT_LE(tilt, c.options.tilt_max + 1e-12);
  EXPECT_GE(c.out.u[0], c.options.kappa * c.plant.mass * c.plant.gravity * (1 - 1e-12));
  EXPECT_LT(c.out.att_d[1], 0.0) << "pitch towards the target (−x)";
}

TEST(Atan2, AgreesWithTheLibraryInEveryQuadrant) {
  for (double y : {-2.0, -0.5, 0.0, 0.7, 3.0}) {
    for (double x : {-1.5, -0.2, 0.4, 2.0}) {
      EXPECT_NEAR(Atan2(y, x), std::atan2(y, x), 1e-15) << y << " " << x;
    }
  }
  EXPECT_NEAR(Atan2(1.0, 0.0), M_PI / 2, 1e-15);
  EXPECT_NEAR(Atan2(-1.0, 0.0), -M_PI / 2, 1e-15);
}

/// Lanes of a Pack evaluation equal the scalar law evaluated on that lane's inputs.
template <class Law>
void ExpectLanesEqualScalar(Law law) {
  constexpr int L = 8;
  using T = Pack<L>;
  PlantParams plant;
  ControllerOptions options;
  const KernelParams<double> ks = MakeKernelParams(plant, Gains{}, options, plant);
  KernelParams<T> kp;
  {
    const double* s = reinterpret_cast<const double*>(&ks);
    T* dst = reinterpret_cast<T*>(&kp);
    for (size_t i = 0; i < sizeof(ks) / sizeof(double); ++i) dst[i] = T(s[i]);
  }
  T x[kStateSize], dx[kStateSize];
  DesiredT<T> d;
  double xs[L][kStateSize];
  DesiredT<double> ds[L];
  for (int l = 0; l < L; ++l) {
    Rng rng(11, l);
    for (int i = 0; i < kStateSize; ++i) xs[l][i] = rng.Uniform(-0.6, 0.6) * (i < 3 ? 5.0 : 1.0);
    for (int i = 0; i < 3; ++i) {
      ds[l].p[i] = rng.Uniform(-2, 2);
      ds[l].v[i] = rng.Uniform(-1, 1);
      ds[l].a[i] = rng.Uniform(-1, 1);
    }
    ds[l].yaw = rng.Uniform(-3, 3);
    for (int i = 0; i < kStateSize; ++i) x[i][l] = xs[l][i];
    for (int i = 0; i < 3; ++i) {
      d.p[i][l] = ds[l].p[i];
      d.v[i][l] = ds[l].v[i];
      d.a[i][l] = ds[l].a[i];
    }
    d.yaw[l] = ds[l].yaw;
  }
  ControlOutput<T> out;
  law(kp, x, d, dx, out);
  for (int l = 0; l < L; ++l) {
    double dxs[kStateSize];
    ControlOutput<double> os;
    law(ks, xs[l], ds[l], dxs, os);
    // the vector kernels (atan, asin, sincos, sqrt) are within 1 ulp of the library's
    constexpr double kRel = 1e-13;
    for (int i = 0; i < 4; ++i) EXPECT_LE(test::RelDiff(os.u[i], out.u[i][l]), kRel) << l << " u" << i;
    for (int j = 0; j < 3; ++j) EXPECT_LE(test::RelDiff(os.att_d[j], out.att_d[j][l]), kRel) << l;
    for (int i = 12; i < kStateSize; ++i) EXPECT_LE(test::RelDiff(dxs[i], dx[i][l]), kRel) << l;
  }
}

TEST(Baselines, PackLanesEqualTheScalarLaw) {
  const PidGains pid;
  const Se3Gains se3;
  ExpectLanesEqualScalar([&](const auto& k, const auto* x, const auto& d, auto* dx, auto& out) {
    using P = std::decay_t<decltype(k.gravity)>;
    using T = std::decay_t<decltype(*x)>;
    PidLaw::Params<P> g;
    for (int l = 0; l < kLanesOf<P>; ++l) SetLawLane<PidLaw, P>(g, l, pid);
    PidLaw::Evaluate<ReferenceMath>(k, g, x, AttitudeTrig<T>(x + kAtt), d, dx, out);
  });
  ExpectLanesEqualScalar([&](const auto& k, const auto* x, const auto& d, auto* dx, auto& out) {
    using P = std::decay_t<decltype(k.gravity)>;
    using T = std::decay_t<decltype(*x)>;
    Se3Law::Params<P> g;
    for (int l = 0; l < kLanesOf<P>; ++l) SetLawLane<Se3Law, P>(g, l, se3);
    Se3Law::Evaluate<ReferenceMath>(k, g, x, AttitudeTrig<T>(x + kAtt), d, dx, out);
  });
}

TEST(Gains, LinearAblationIsMuEqualsNuEqualsOneOnly) {
  Gains g;
  g.mu = 1.0;
  g.nu = 1.0;
  EXPECT_NO_THROW(g.Validate());
  EXPECT_TRUE(g.linear_ablation());
  g.nu = 0.99;
  EXPECT_THROW(g.Validate(), FieldError);
  g.mu = 1.01;
  g.nu = 1.0;
  EXPECT_THROW(g.Validate(), FieldError);
}

TEST(BaselineGains, InvalidValuesNameTheField) {
  PidGains p;
  p.kd_att[1] = 0.0;
  try {
    p.Validate();
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "pid.kd_att");
    EXPECT_NE(std::string(e.what()).find("kd_att > 0"), std::string::npos) << e.what();
  }
  Se3Gains s;
  s.kx[0] = -1.0;
  EXPECT_THROW(s.Validate(), FieldError);
}

}  // namespace
}  // namespace ftq
