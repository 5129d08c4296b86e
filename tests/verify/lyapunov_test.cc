// The Lyapunov check: its own α1/α2 against core's control law, the controller-state reconstruction
// against the run's final state, the Ceres fit on a planted network, the decay test on planted V(t).
#include <gtest/gtest.h>

#include <cmath>

#include "ftq/random.h"
#include "ftq/rk4.h"
#include "ftq/scenario_io.h"
#include "ftq/verify/lyapunov.h"

namespace ftq::verify {
namespace {

double Sig(double x, double a) { return std::copysign(std::pow(std::fabs(x), a), x); }

// A random 24-state around hover with small errors (some components inside ε = 0.1, some outside).
void RandomState(Rng& rng, double* x) {
  for (int i = 0; i < kStateSize; ++i) x[i] = 0.0;
  for (int i = 0; i < 3; ++i) {
    x[kPos + i] = rng.Uniform(-0.3, 0.3);
    x[kVel + i] = rng.Uniform(-0.5, 0.5);
    x[kAtt + i] = rng.Uniform(-0.3, 0.3);
    x[kRate + i] = rng.Uniform(-1.0, 1.0);
    x[kVarthetaHat + i] = rng.Uniform(0.0, 2.0);
    x[kThetaHat + i] = rng.Uniform(0.0, 2.0);
    x[kZeta1 + i] = rng.Uniform(-0.2, 0.2);
    x[kZeta2 + i] = rng.Uniform(-1.0, 1.0);
  }
}

// The check reads ξ2, Z2 (and α1, α2) from core's ControlOutput. They must be the values that drive
// core's U of eq. (31) (through Z2) and U1, Θ_d of eqs. (44), (3) (through ξ2), with ξ2 = v − α2 and
// Z2 = Ω − α1: the law written again here from SPEC §4, agreement to 1e-9 relative.
TEST(Lyapunov, ExposedVirtualControlsDriveCoreControlLaw) {
  for (Switching sw : {Switching::kPerComponent, Switching::kNorm}) {
    Gains g;
    g.mu = 5.0 / 3.0;  // exponents far from 1 so that a wrong sig^a would show
    g.nu = 0.6;
    ControllerOptions c;
    c.switching = sw;
    c.safeguard = false;  // U1 and Θ_d are then eq. (3) of Ũ directly
    const PlantParams plant;
    const KernelParams<double> k = MakeKernelParams(plant, g, c, plant);
    Rng rng(3, sw == Switching::kNorm);
    for (int trial = 0; trial < 50; ++trial) {
      double x[kStateSize], dx[kStateSize];
      RandomState(rng, x);
      DesiredT<double> d{{0.1, -0.1, 0.2}, {0.3, 0.0, -0.2}, 0.1};
      ControlDetail<double> out;
      EvaluateController<ReferenceMath>(k, x, AttitudeTrig<double>(x + kAtt), d, dx, out);
      const Vec3 z1{out.z1[0], out.z1[1], out.z1[2]};
      const Vec3 z2{out.z2[0], out.z2[1], out.z2[2]};
      for (int j = 0; j < 3; ++j) EXPECT_EQ(z2[j], x[kRate + j] - out.alpha1[j]);
      for (int j = 0; j < 3; ++j) {
        const double s_sq = ReferenceMath::RbfNormSq(z1[j], z2[j]);
        const double u = plant.inertia[j] * (-g.rho21[j] * Sig(z2[j], 2 * g.mu - 1) -
                                             g.rho22[j] * Sig(z2[j], 2 * g.nu - 1) - z1[j] -
                                             s_sq * z2[j] * x[kThetaHat + j] / (2 * g.a) - z2[j] / (2 * g.a));
        EXPECT_NEAR(u, out.u[1 + j], 1e-9 * (1 + std::fabs(u))) << "axis " << j;
      }
      const Vec3 xi1{out.xi1[0], out.xi1[1], out.xi1[2]};
      const Vec3 xi2{out.xi2[0], out.xi2[1], out.xi2[2]};
      for (int i = 0; i < 3; ++i) EXPECT_EQ(xi2[i], x[kVel + i] - out.alpha2[i]);
      // α2 of eq. (42) from SPEC §4 (per-component switching only: the norm form needs ‖ξ1‖)
      if (sw == Switching::kPerComponent) {
        for (int i = 0; i < 3; ++i) {
          const double e = xi1[i], eps = g.eps2, k2 = g.lambda12[i];
          const double a_term = std::fabs(e) < eps
                                    ? e * (-(2 - g.nu) * std::pow(eps, 2 * g.nu - 2) * k2) +
                                          e * e * e * (-(g.nu - 1) * std::pow(eps, 2 * g.nu - 4) * k2)
                                    : -k2 * Sig(e, 2 * g.nu - 1);
          const double alpha2 = -g.lambda11[i] * Sig(e, 2 * g.mu - 1) + a_term + d.v[i];
          EXPECT_NEAR(alpha2, out.alpha2[i], 1e-9 * (1 + std::fabs(alpha2))) << "axis " << i;
        }
      }
      double ut[3];
      for (int i = 0; i < 3; ++i) {
        const double s_sq = ReferenceMath::RbfNormSq(xi1[i], xi2[i]);
        ut[i] = -g.lambda21[i] * Sig(xi2[i], 2 * g.mu - 1) - g.lambda22[i] * Sig(xi2[i], 2 * g.nu - 1) -
                xi2[i] / (2 * g.a_tilde) - xi1[i] - s_sq * xi2[i] * x[kVarthetaHat + i] / (2 * g.a_tilde);
      }
      const double uz_g = ut[2] + plant.gravity;
      const double u1 = plant.mass * std::sqrt(ut[0] * ut[0] + ut[1] * ut[1] + uz_g * uz_g);
      if (!(uz_g > 0.5)) continue;  // eq. (3) is ill-conditioned near Ũz + g = 0
      EXPECT_NEAR(u1, out.u[0], 1e-9 * u1);
      const double theta_d = std::atan((ut[0] * std::cos(d.yaw) + ut[1] * std::sin(d.yaw)) / uz_g);
      EXPECT_NEAR(theta_d, out.att_d[1], 1e-9);
    }
  }
}

Scenario ShortRun() {
  Scenario s = DefaultScenario();
  s.trajectory.type = TrajectoryType::kSetpoint;
  s.simulation.t_end = 1.5;
  s.simulation.record_interval = s.simulation.dt;
  s.initial.position = {0.4, -0.3, 0.5};
  s.initial.velocity = {0.2, 0.1, -0.1};
  s.initial.attitude = {0.1, -0.2, 0.3};
  s.initial.body_rates = {0.5, -0.2, 0.1};
  s.initial.theta_hat = {0.2, 0.1, 0.3};
  return s;
}

// Re-running the controller ODE from the recorded plant states recovers the controller state the
// simulator carried: the batched path (FastMath) and the reconstruction (ReferenceMath) differ by
// rounding only, accumulated over 1500 steps; 1e-8 is far below any physical effect and far above
// double rounding. Without the reconstruction (controller states frozen at their initial values) the
// error is of order 1, so the test can fail.
TEST(Lyapunov, ReconstructionRecoversTheControllerState) {
  const Scenario s = ShortRun();
  BatchProblem pb = ProblemFromScenario(s, true);
  const BatchResult res = SimulateBatch(pb, BatchOptions{1});
  ASSERT_FALSE(res.instances[0].diverged());
  const RunReconstruction r =
      Reconstruct(pb.instances[0], s.trajectory, s.simulation, res.recordings[0], res.instances[0]);
  EXPECT_TRUE(r.complete);
  EXPECT_LT(r.controller_state_error, 1e-8);
  EXPECT_LT(r.desired_attitude_error, 1e-8);
  // The estimates did move (so the comparison above is not trivially about constants).
  double moved = 0.0;
  for (int i = 0; i < 3; ++i) moved += std::fabs(res.instances[0].final_state[kThetaHat + i] - s.initial.theta_hat[i]);
  EXPECT_GT(moved, 1e-3);
  ASSERT_EQ(r.attitude.t.size(), res.recordings[0].rows.size());
  // ξ1 is the recorded position error.
  const RecordRow& row = res.recordings[0].rows[100];
  EXPECT_NEAR(r.position.e1[100][0], row[1] - row[13], 1e-15);
  // A coarser recording is refused rather than silently approximated.
  SimOptions coarse = s.simulation;
  coarse.record_interval = 10 * coarse.dt;
  EXPECT_THROW(Reconstruct(pb.instances[0], s.trajectory, coarse, res.recordings[0], res.instances[0]),
               std::invalid_argument);
}

// A planted network: f = S(X) W_true sampled on a grid over Ω_z. The fit recovers θ = ‖W_true‖² and
// δ̄ ≈ 0 (tolerances: the least-squares problem is well posed on a 41 × 41 grid; Ceres' LM converges
// to ~1e-10 relative).
TEST(Lyapunov, FitRecoversAPlantedNetwork) {
  Rng rng(8, 0);
  std::array<std::array<double, 25>, 3> w_true{};
  for (auto& w : w_true) {
    for (double& v : w) v = rng.Uniform(-2.0, 2.0);
  }
  SubsystemSeries s;
  const int n = 41;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const double e1 = -2.5 + 5.0 * a / (n - 1), e2 = -2.5 + 5.0 * b / (n - 1);
      Vec3 f{};
      for (int j = 0; j < 3; ++j) {
        int node = 0;
        for (double ca : kRbfCenters) {
          for (double cb : kRbfCenters) {
            f[j] += w_true[j][node++] * std::exp(-((e1 - ca) * (e1 - ca) + (e2 - cb) * (e2 - cb)) / kRbfWidthSq);
          }
        }
      }
      s.t.push_back(s.t.size() * 0.001);
      s.e1.push_back({e1, e1, e1});
      s.e2.push_back({e2, e2, e2});
      s.estimate.push_back({0, 0, 0});
      s.unknown.push_back(f);
    }
  }
  // Points outside Ω_z (|e| > R) are excluded from the fit even though they are planted too.
  s.t.push_back(s.t.size() * 0.001);
  s.e1.push_back({9, 9, 9});
  s.e2.push_back({0, 0, 0});
  s.estimate.push_back({0, 0, 0});
  s.unknown.push_back({1e6, 1e6, 1e6});
  s.t.push_back(s.t.size() * 0.001);  // the last instant is not interior: a filler
  s.e1.push_back({0, 0, 0});
  s.e2.push_back({0, 0, 0});
  s.estimate.push_back({0, 0, 0});
  s.unknown.push_back({0, 0, 0});
  LyapunovOptions o;
  o.fit_stride = 1;
  const RbfFit fit = FitNetworks({&s}, o, /*ridge=*/0.0);
  for (int j = 0; j < 3; ++j) {
    double theta = 0.0;
    for (double v : w_true[j]) theta += v * v;
    EXPECT_NEAR(fit.theta[j], theta, 1e-6 * theta) << "axis " << j;
  }
  EXPECT_LT(fit.delta_bar, 1e-6);
  EXPECT_EQ(fit.samples_outside, 3);  // the planted outlier, once per axis
}

// V(t) from the exact solution of V̇ = −k (ρ̃_h V^μ + ρ_l V^ν): with k = 2 the decay is faster than
// (41) demands (no violation), with k = 0.5 slower (every point outside the residual set violates).
TEST(Lyapunov, DecayCheckCountsSlowDecay) {
  Gains g;
  g.mu = 5.0 / 3.0;
  g.nu = 0.6;
  const SubsystemBound b = ComputeFixedTimeBounds(g).attitude;
  for (double rate : {2.0, 0.5}) {
    SubsystemSeries s;
    double v = 2.0;
    const double h = 1e-3;
    for (int k = 0; k < 3000; ++k) {
      s.t.push_back(k * h);
      s.e1.push_back({std::sqrt(2.0 * v), 0.0, 0.0});
      s.e2.push_back({0.0, 0.0, 0.0});
      s.estimate.push_back({0.0, 0.0, 0.0});
      s.unknown.push_back({0.0, 0.0, 0.0});
      // core's RK4 step on the planted law, 10 substeps per sample
      const auto f = [&](double, const double* x, double* dx) {
        dx[0] = -rate * (b.rho_h_tilde * std::pow(x[0], g.mu) + b.rho_l * std::pow(x[0], g.nu));
      };
      for (int sub = 0; sub < 10; ++sub) {
        const double hh = h / 10;
        double k1, k, ksum, next;
        f(0.0, &v, &k1);
        Rk4Step<1>(f, 0.0, hh, hh, &v, &k1, &next, &k, &ksum);
        v = next;
      }
    }
    DecaySpec spec;
    spec.bound = b;
    spec.C = 0.0;
    spec.residual_radius = 1e-3;
    spec.mu = g.mu;
    spec.nu = g.nu;
    const DecayCheck c = CheckDecay({&s}, {0}, spec);
    EXPECT_EQ(c.points, 2998);
    EXPECT_GT(c.outside_residual, 100);
    if (rate > 1.0) {
      EXPECT_EQ(c.violations, 0);
      EXPECT_LT(c.worst_excess, 0.0);
    } else {
      EXPECT_EQ(c.violations, c.outside_residual);
      EXPECT_GT(c.worst_excess, 0.0);
    }
    EXPECT_EQ(c.violations_without_c, c.violations);  // C = 0: the two forms coincide
  }
}

// End to end on a short run: finite constants and a report with every field.
TEST(Lyapunov, RunLyapunovCheckEndToEnd) {
  Scenario s = ShortRun();
  VerifyOptions o;
  o.samples = 4;
  o.lyapunov.runs = 2;
  o.falsification.starts = 0;
  const VerifyProblem p = VerifyProblem::Make(s, o);
  const std::vector<SampleOutcome> mc = RunSettlingStudy(p);
  const LyapunovReport r = RunLyapunovCheck(p, VectorRecords<SampleOutcome>(mc));
  ASSERT_TRUE(r.ran);
  ASSERT_EQ(r.runs.size(), 2u);
  for (const RunReconstruction& run : r.runs) EXPECT_LT(run.controller_state_error, 1e-6);
  for (const SubsystemLyapunov* sub : {&r.position, &r.attitude}) {
    EXPECT_TRUE(std::isfinite(sub->C));
    EXPECT_GT(sub->C, 1.5);  // C ≥ (3/2) a with a = 1
    EXPECT_TRUE(std::isfinite(sub->residual_radius));
    EXPECT_GT(sub->fit.samples_used, 0);
    EXPECT_GT(sub->tracking.points, 0);
  }
  const nlohmann::json j = LyapunovReportToJson(r);
  EXPECT_TRUE(j["attitude"].contains("delta_bar"));
  EXPECT_TRUE(j["position"]["full"].contains("violations"));
  EXPECT_EQ(j["bound"], "printed");
}

// --bound corrected checks (41) as SPEC 5a reads it: the same fit, C plus the switching term of (22),
// the corrected ρ̃_h in the residual radius.
TEST(Lyapunov, TheCorrectedReadingAddsTheSwitchingTermToC) {
  const Scenario s = ShortRun();
  VerifyOptions o;
  o.samples = 4;
  o.lyapunov.runs = 2;
  o.lyapunov.ridge_sweep = false;  // one fit, so both readings use the same θ and δ̄
  o.falsification.starts = 0;
  const VerifyProblem printed = VerifyProblem::Make(s, o);
  o.bound = BoundKind::kCorrected;
  const VerifyProblem corrected = VerifyProblem::Make(s, o);
  const std::vector<SampleOutcome> mc = RunSettlingStudy(printed);
  const LyapunovReport a = RunLyapunovCheck(printed, VectorRecords<SampleOutcome>(mc));
  const LyapunovReport b = RunLyapunovCheck(corrected, VectorRecords<SampleOutcome>(mc));
  ASSERT_TRUE(a.ran && b.ran);
  EXPECT_EQ(b.bound, BoundKind::kCorrected);
  EXPECT_EQ(LyapunovReportToJson(b)["bound"], "corrected");
  const FixedTimeBounds bounds = ComputeFixedTimeBounds(s.gains);
  const std::pair<const SubsystemLyapunov*, const SubsystemLyapunov*> pairs[] = {{&a.position, &b.position},
                                                                               {&a.attitude, &b.attitude}};
  const SubsystemBound* subs[] = {&bounds.position, &bounds.attitude};
  for (int k = 0; k < 2; ++k) {
    const auto [pa, pb] = pairs[k];
    ASSERT_EQ(pa->fit.theta, pb->fit.theta);
    EXPECT_DOUBLE_EQ(pb->C, pa->C + subs[k]->C_switching);
    EXPECT_DOUBLE_EQ(pb->residual_radius,
                     ResidualRadius(*subs[k], pb->C, s.gains.mu, s.gains.nu, BoundKind::kCorrected));
  }
}

}  // namespace
}  // namespace ftq::verify
