#include "ftq/verify/lyapunov.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "ftq/rk4.h"
#include "ftq/trajectory.h"

namespace ftq::verify {
namespace {

constexpr int kNodes = 25;  // 5 × 5 centres of core's RBF grid

double NormSq(const Vec3& v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; }

/// s_k(X) = exp(−‖X − c_k‖²/η²), in the node order of ReferenceMath::RbfNormSq.
std::array<double, kNodes> Basis(double e1, double e2) {
  std::array<double, kNodes> s{};
  int n = 0;
  for (double ca : kRbfCenters) {
    for (double cb : kRbfCenters) {
      const double d1 = e1 - ca, d2 = e2 - cb;
      s[n++] = std::exp(-(d1 * d1 + d2 * d2) / kRbfWidthSq);
    }
  }
  return s;
}

/// One closed-loop right-hand side as the simulator evaluates it, continuous control, no noise.
void ClosedLoopRhs(const KernelParams<double>& k, const double* x, const Desired& d, double* dx,
                   ControlDetail<double>& out) {
  double applied[4];
  const Exogenous<double>* exo = nullptr;     // no noise (RunLyapunovCheck refuses it)
  EvaluateClosedLoop<ReferenceMath>(k, x, d, exo, dx, out, applied);
}

/// ‖S(X)‖² W-residual: r = S(X)·W − f, ∂r/∂W = S(X).
class RbfResidual final : public ceres::SizedCostFunction<1, kNodes> {
 public:
  RbfResidual(double e1, double e2, double f) : s_(Basis(e1, e2)), f_(f) {}
  bool Evaluate(double const* const* w, double* r, double** jac) const override {
    double sum = -f_;
    for (int n = 0; n < kNodes; ++n) sum += s_[n] * w[0][n];
    r[0] = sum;
    if (jac != nullptr && jac[0] != nullptr) {
      for (int n = 0; n < kNodes; ++n) jac[0][n] = s_[n];
    }
    return true;
  }

 private:
  std::array<double, kNodes> s_;
  double f_;
};

/// √(λN) W: the ridge term that picks the small-norm solution where the data leave nodes unseen.
class RidgeResidual final : public ceres::SizedCostFunction<kNodes, kNodes> {
 public:
  explicit RidgeResidual(double scale) : scale_(scale) {}
  bool Evaluate(double const* const* w, double* r, double** jac) const override {
    for (int n = 0; n < kNodes; ++n) r[n] = scale_ * w[0][n];
    if (jac != nullptr && jac[0] != nullptr) {
      for (int i = 0; i < kNodes * kNodes; ++i) jac[0][i] = 0.0;
      for (int n = 0; n < kNodes; ++n) jac[0][n * kNodes + n] = scale_;
    }
    return true;
  }

 private:
  double scale_;
};

bool Inside(double e1, double e2, double radius) { return std::fabs(e1) <= radius && std::fabs(e2) <= radius; }

/// V of one instant: tracking part, and the full V2 of (38) with θ̃ = θ − θ̂ weighted by 1/β.
double LyapunovValue(const SubsystemSeries& s, size_t k, bool full, const Vec3& theta, const Vec3& beta) {
  double v = 0.5 * NormSq(s.e1[k]) + 0.5 * NormSq(s.e2[k]);
  if (full) {
    for (int j = 0; j < 3; ++j) {
      const double tt = theta[j] - s.estimate[k][j];
      v += 0.5 * tt * tt / beta[j];
    }
  }
  return v;
}

nlohmann::json DecayToJson(const DecayCheck& c) {
  nlohmann::json runs = nlohmann::json::array();
  for (const DecayCheck::RunInSet& r : c.runs) {
    runs.push_back({{"sample", r.sample},
                    {"reached_residual_set", r.in_set.settled},
                    {"time_in_residual_set",
                     r.in_set.settled ? nlohmann::json(r.in_set.time) : nlohmann::json(nullptr)}});
  }
  nlohmann::json worst = nullptr;
  if (c.outside_residual > 0) {
    worst = {{"sample", c.worst_sample}, {"t", c.worst_t},         {"V", c.worst_v},
             {"Vdot", c.worst_vdot},     {"bound", c.worst_bound}, {"excess", c.worst_excess}};
  }
  return {{"points", c.points},
          {"vacuous", c.outside_residual == 0},
          {"points_in_fit_region", c.points_in_region},
          {"outside_residual_set", c.outside_residual},
          {"violations", c.violations},
          {"violations_in_fit_region", c.violations_in_region},
          {"violations_without_C", c.violations_without_c},
          {"worst", worst},
          {"runs", runs}};
}

/// The unknown functions each network stands for, by central differences on the recorded grid
/// (interior instants; zero at the first and last).
void EstimateUnknowns(const Instance& in, const std::vector<RecordRow>& rows, RunReconstruction& out) {
  const PlantParams& model = in.model();
  SubsystemSeries& ps = out.position;
  SubsystemSeries& as = out.attitude;
  for (size_t r = 1; r + 1 < rows.size(); ++r) {
    const RecordRow& row = rows[r];
    const double inv_2h = 1.0 / (rows[r + 1][0] - rows[r - 1][0]);
    const AttitudeTrig<double> tr(&row[7]);
    const double re3[3] = {tr.cphi * tr.stheta * tr.cpsi + tr.sphi * tr.spsi,
                           tr.cphi * tr.stheta * tr.spsi - tr.sphi * tr.cpsi, tr.cphi * tr.ctheta};
    for (int j = 0; j < 3; ++j) {
      // eq. (26): U(X) = S1F2 + Bτ − α̇1 = ż2 − S̃1 U, with S̃1 = J⁻¹ of the controller's model
      as.unknown[r][j] = (as.e2[r + 1][j] - as.e2[r - 1][j]) * inv_2h - row[20 + j] / model.inertia[j];
      // position analogue: Λ2F_uc − α̇2 = ξ̇2 − Ũ, Ũ of eq. (2) at the actual attitude
      const double u_tilde = row[19] / model.mass * re3[j] - (j == 2 ? in.plant.gravity : 0.0);
      ps.unknown[r][j] = (ps.e2[r + 1][j] - ps.e2[r - 1][j]) * inv_2h - u_tilde;
    }
  }
}

}  // namespace

DecayCheck CheckDecay(const std::vector<const SubsystemSeries*>& series,
                      const std::vector<long long>& samples, const DecaySpec& spec) {
  const SubsystemBound& b = spec.bound;
  const double radius = spec.residual_radius;
  DecayCheck c;
  bool have_worst = false;
  for (size_t r = 0; r < series.size(); ++r) {
    const SubsystemSeries& s = *series[r];
    const size_t n = s.t.size();
    std::vector<double> v(n);
    for (size_t k = 0; k < n; ++k) v[k] = LyapunovValue(s, k, spec.full, spec.theta, spec.beta);
    for (size_t k = 1; k + 1 < n; ++k) {
      ++c.points;
      bool in_region = true;
      for (int j = 0; j < 3; ++j) in_region = in_region && Inside(s.e1[k][j], s.e2[k][j], spec.fit_radius);
      c.points_in_region += in_region;
      if (!(v[k] > radius)) continue;
      ++c.outside_residual;
      const double vdot = (v[k + 1] - v[k - 1]) / (s.t[k + 1] - s.t[k - 1]);
      const double decay = -b.RhoHTilde(spec.kind) * std::pow(v[k], spec.mu) - b.rho_l * std::pow(v[k], spec.nu);
      const double bound = decay + spec.C;
      if (vdot > bound) {
        ++c.violations;
        c.violations_in_region += in_region;
      }
      if (vdot > decay) ++c.violations_without_c;
      const double excess = vdot - bound;
      if (!have_worst || excess > c.worst_excess) {
        have_worst = true;
        c.worst_excess = excess;
        c.worst_sample = samples[r];
        c.worst_t = s.t[k] - spec.t_start;
        c.worst_v = v[k];
        c.worst_vdot = vdot;
        c.worst_bound = bound;
      }
    }
    SettlingResult in_set = SettlingFromSamples(s.t, v, radius);
    in_set.time = in_set.settled ? in_set.time - spec.t_start : 0.0;
    c.runs.push_back({samples[r], in_set});
  }
  return c;
}

RunReconstruction Reconstruct(const Instance& in, const TrajectorySpec& traj, const SimOptions& sim,
                              const Recording& rec, const InstanceResult& result) {
  if (sim.record_every() != 1) {
    throw std::invalid_argument("Reconstruct needs a recording at every step (record_interval = dt)");
  }
  if (in.controller.control_rate > 0.0) {
    throw std::invalid_argument("Reconstruct supports continuous control only (control_rate = 0)");
  }
  const KernelParams<double> k = MakeKernelParams(in.plant, in.gains, in.controller, in.model());
  RunReconstruction out;
  out.complete = !result.diverged();
  const auto& rows = rec.rows;
  const size_t n = rows.size();
  if (n == 0) return out;

  double c[12] = {};  // ϑ̂, θ̂, ζ1, ζ2: the controller part of the 24-state
  for (int i = 0; i < 3; ++i) {
    c[i] = in.initial.vartheta_hat[i];
    c[3 + i] = in.initial.theta_hat[i];
  }
  auto full_state = [&](const RecordRow& row, const double* ctrl, double* x) {
    for (int i = 0; i < 12; ++i) x[i] = row[1 + i];
    for (int i = 0; i < 12; ++i) x[12 + i] = ctrl[i];
  };
  double x[kStateSize], dx[kStateSize];
  ControlDetail<double> o;  // with ξ2, Z2
  {  // the controller's states at t_0, as the driver sets them (command filter at Θ_d(t_0))
    full_state(rows[0], c, x);
    StartControllerStates<ReferenceMath>(k, {}, x, EvaluateTrajectory(traj, rows[0][0]), dx, o);
    for (int i = 0; i < 12; ++i) c[i] = x[12 + i];
  }
  SubsystemSeries& ps = out.position;
  SubsystemSeries& as = out.attitude;
  for (SubsystemSeries* s : {&ps, &as}) {
    s->t.resize(n);
    s->e1.resize(n);
    s->e2.resize(n);
    s->estimate.resize(n);
    s->unknown.assign(n, Vec3{0.0, 0.0, 0.0});
  }
  for (size_t r = 0; r < n; ++r) {
    const RecordRow& row = rows[r];
    const double t = row[0];
    const Desired d = EvaluateTrajectory(traj, t);
    full_state(row, c, x);
    ClosedLoopRhs(k, x, d, dx, o);
    for (int j = 0; j < 3; ++j) {
      out.desired_attitude_error = std::max(out.desired_attitude_error, std::fabs(o.att_d[j] - row[16 + j]));
    }
    const Vec3 xi1{o.xi1[0], o.xi1[1], o.xi1[2]};
    const Vec3 z1{o.z1[0], o.z1[1], o.z1[2]};
    ps.t[r] = as.t[r] = t;
    ps.e1[r] = xi1;
    ps.e2[r] = {o.xi2[0], o.xi2[1], o.xi2[2]};  // ξ2 = v − α2, as the controller computed it
    ps.estimate[r] = {c[0], c[1], c[2]};
    as.e1[r] = z1;
    as.e2[r] = {o.z2[0], o.z2[1], o.z2[2]};  // Z2 = Ω − α1
    as.estimate[r] = {c[3], c[4], c[5]};
    if (r + 1 == n) break;
    // One RK4 step of the closed loop from the recorded plant state (core's step, as the
    // simulator takes it); keep the controller part.
    const auto rhs = [&](double ts, const double* xs, double* dxs) {
      ClosedLoopRhs(k, xs, EvaluateTrajectory(traj, ts), dxs, o);
    };
    double next[kStateSize], k_stage[kStateSize], k_sum[kStateSize];
    Rk4Step<kStateSize>(rhs, t, sim.dt, rows[r + 1][0], x, dx, next, k_stage, k_sum);
    for (int i = 0; i < 12; ++i) c[i] = next[12 + i];
  }
  for (int i = 0; i < 12; ++i) {
    out.controller_state_error = std::max(out.controller_state_error, std::fabs(c[i] - result.final_state[12 + i]));
  }
  EstimateUnknowns(in, rows, out);
  return out;
}

RbfFit FitNetworks(const std::vector<const SubsystemSeries*>& series, const LyapunovOptions& o,
                   double ridge) {
  RbfFit fit;
  fit.ridge = ridge;
  double sum_sq = 0.0;
  long long n_res = 0;
  double worst_cost = -1.0;
  for (int j = 0; j < 3; ++j) {
    ceres::Problem::Options problem_options;
    ceres::Problem problem(problem_options);
    double* w = fit.weights[j].data();
    problem.AddParameterBlock(w, kNodes);
    long long used = 0;
    for (const SubsystemSeries* s : series) {
      const size_t n = s->t.size();
      for (size_t k = 1; k + 1 < n; k += static_cast<size_t>(o.fit_stride)) {
        const double e1 = s->e1[k][j], e2 = s->e2[k][j];
        if (!Inside(e1, e2, o.fit_radius)) {
          ++fit.samples_outside;
          continue;
        }
        problem.AddResidualBlock(new RbfResidual(e1, e2, s->unknown[k][j]), nullptr, w);
        ++used;
      }
    }
    fit.samples_used += used;
    if (used == 0) continue;
    if (ridge > 0.0) {
      problem.AddResidualBlock(new RidgeResidual(std::sqrt(ridge * static_cast<double>(used))), nullptr, w);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.max_num_iterations = 50;
    so.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (summary.final_cost > worst_cost) {
      worst_cost = summary.final_cost;
      fit.solver_report = "axis " + std::to_string(j) + ": " + summary.BriefReport();
    }
    fit.theta[j] = std::inner_product(w, w + kNodes, w, 0.0);
  }
  // Residuals: RMS over the fit samples, δ̄ over every interior instant with all axes in Ω_z.
  for (const SubsystemSeries* s : series) {
    const size_t n = s->t.size();
    for (size_t k = 1; k + 1 < n; ++k) {
      bool all_inside = true;
      double delta_sq = 0.0;
      for (int j = 0; j < 3; ++j) {
        const double e1 = s->e1[k][j], e2 = s->e2[k][j];
        const bool inside = Inside(e1, e2, o.fit_radius);
        all_inside = all_inside && inside;
        const auto basis = Basis(e1, e2);
        const double r = std::inner_product(basis.begin(), basis.end(), fit.weights[j].begin(), 0.0) -
                         s->unknown[k][j];
        delta_sq += r * r;
        if (inside && (k - 1) % static_cast<size_t>(o.fit_stride) == 0) {
          sum_sq += r * r;
          ++n_res;
        }
      }
      if (all_inside) fit.delta_bar = std::max(fit.delta_bar, std::sqrt(delta_sq));
    }
  }
  fit.rms_residual = n_res > 0 ? std::sqrt(sum_sq / static_cast<double>(n_res)) : 0.0;
  return fit;
}

namespace {

/// Why the check cannot run on this problem, or "": it is of the ftbnn law's inequality (41), with
/// continuous control and without measurement noise (the recording holds the true states).
std::string Unsupported(const VerifyProblem& p) {
  if (!p.has_bound()) return p.no_bound;
  if (p.scenario.controller.control_rate > 0.0) {
    return "zero-order-hold control (controller.control_rate > 0) is not supported";
  }
  const DisturbanceParams& dist = p.scenario.disturbances;
  for (const Vec3* noise : {&dist.noise_position, &dist.noise_velocity, &dist.noise_attitude, &dist.noise_body_rates}) {
    if ((*noise)[0] != 0.0 || (*noise)[1] != 0.0 || (*noise)[2] != 0.0) {
      return "measurement noise (disturbances.noise_*) is not supported: the controller acted on "
             "states the recording does not hold";
    }
  }
  return "";
}

/// Runs spread over the initial position error: the quantiles (i + 1/2)/runs of the outcomes.
/// One (error, index) pair per sample is held (ties by index: a deterministic order), and the
/// chosen runs' outcomes alone are read back.
std::vector<SampleOutcome> PickRuns(const OutcomeStore& mc, int runs_wanted) {
  std::vector<std::pair<double, long long>> order;
  mc.ForEach([&](long long i, const SampleOutcome& o) { order.emplace_back(o.initial_position_error, i); });
  std::sort(order.begin(), order.end());
  std::vector<long long> picked;
  const size_t n = order.size();
  const size_t runs = std::min(n, static_cast<size_t>(runs_wanted));
  for (size_t i = 0; i < runs; ++i) {
    const long long c = order[std::min(n - 1, (2 * i + 1) * n / (2 * runs))].second;
    if (picked.empty() || picked.back() != c) picked.push_back(c);
  }
  order = {};
  std::vector<SampleOutcome> chosen;
  for (long long c : picked) chosen.push_back(mc.At(c));
  return chosen;
}

/// One subsystem: the fit with the smallest C over the ridge values tried, its residual radius,
/// and inequality (41) along the runs for V tracking, full and ideal (C = 0).
void CheckSubsystem(const VerifyProblem& p, const std::vector<const SubsystemSeries*>& series,
                    const std::vector<long long>& samples, const SubsystemBound& bound, double a,
                    const Vec3& beta, SubsystemLyapunov& out) {
  const LyapunovOptions& lo = p.options.lyapunov;
  const Gains& g = p.scenario.gains;
  std::vector<double> ridges{lo.ridge};
  if (lo.ridge_sweep) {
    for (double r : {1e-6, 1e-4, 1e-2, 1.0, 100.0}) ridges.push_back(r);
  }
  for (double ridge : ridges) {
    const RbfFit fit = FitNetworks(series, lo, ridge);
    const double C = ResidualConstant(bound, fit.theta, fit.delta_bar, a, g.mu, g.nu, p.options.bound);
    out.ridge_tried.emplace_back(ridge, C);
    if (out.ridge_tried.size() == 1 || C < out.C) {
      out.fit = fit;
      out.C = C;
    }
  }
  out.residual_radius = ResidualRadius(bound, out.C, g.mu, g.nu, p.options.bound);
  DecaySpec spec{.bound = bound, .kind = p.options.bound, .C = out.C, .residual_radius = out.residual_radius,
                 .mu = g.mu, .nu = g.nu, .theta = out.fit.theta, .beta = beta, .full = false,
                 .fit_radius = lo.fit_radius, .t_start = p.scenario.simulation.t_start};
  out.tracking = CheckDecay(series, samples, spec);
  spec.full = true;
  out.full = CheckDecay(series, samples, spec);
  spec.full = false;  // ideal: the decay alone (C = 0, residual radius 0)
  spec.C = spec.residual_radius = 0.0;
  out.ideal = CheckDecay(series, samples, spec);
}

}  // namespace

LyapunovReport RunLyapunovCheck(const VerifyProblem& p, const OutcomeStore& mc) {
  LyapunovReport rep;
  const LyapunovOptions& lo = p.options.lyapunov;
  if (lo.runs == 0 || mc.size() == 0) {
    rep.skipped = "lyapunov.runs = 0";
    return rep;
  }
  rep.skipped = Unsupported(p);
  if (!rep.skipped.empty()) return rep;
  const std::vector<SampleOutcome> chosen = PickRuns(mc, lo.runs);
  std::vector<OffsetVector> offsets;
  std::vector<std::uint64_t> streams;
  for (const SampleOutcome& c : chosen) {
    offsets.push_back(c.offsets);
    streams.push_back(c.stream);
  }
  BatchProblem batch = MakeBatch(p, offsets, streams);
  batch.simulation.record_interval = batch.simulation.dt;
  batch.record.resize(offsets.size());
  std::iota(batch.record.begin(), batch.record.end(), 0);
  const BatchResult res = SimulateBatch(batch, BatchOptions{p.options.threads});

  std::vector<long long> samples;
  for (size_t i = 0; i < chosen.size(); ++i) {
    RunReconstruction r = Reconstruct(batch.instances[i], batch.trajectories[0], batch.simulation,
                                      res.recordings[i], res.instances[i]);
    r.sample = chosen[i].index;
    samples.push_back(r.sample);
    rep.runs.push_back(std::move(r));
  }
  const Gains& g = p.scenario.gains;
  const auto check = [&](SubsystemSeries RunReconstruction::*part, const SubsystemBound& bound, double a,
                         const Vec3& beta, SubsystemLyapunov& out) {
    std::vector<const SubsystemSeries*> series;
    for (const RunReconstruction& r : rep.runs) series.push_back(&(r.*part));
    CheckSubsystem(p, series, samples, bound, a, beta, out);
  };
  check(&RunReconstruction::position, p.bounds.position, g.a_tilde, g.beta_pos, rep.position);
  check(&RunReconstruction::attitude, p.bounds.attitude, g.a, g.beta_att, rep.attitude);
  for (RunReconstruction& r : rep.runs) r.position = r.attitude = SubsystemSeries{};
  rep.ran = true;
  rep.bound = p.options.bound;
  return rep;
}

nlohmann::json LyapunovReportToJson(const LyapunovReport& r) {
  if (!r.ran) return {{"ran", false}, {"skipped", r.skipped}};
  nlohmann::json runs = nlohmann::json::array();
  for (const RunReconstruction& run : r.runs) {
    runs.push_back({{"sample", run.sample},
                    {"complete", run.complete},
                    {"controller_state_error", run.controller_state_error},
                    {"desired_attitude_error", run.desired_attitude_error}});
  }
  auto sub = [](const SubsystemLyapunov& s) {
    nlohmann::json tried = nlohmann::json::array();
    for (const auto& [ridge, C] : s.ridge_tried) tried.push_back({{"ridge", ridge}, {"C", C}});
    return nlohmann::json{{"theta", s.fit.theta},
                          {"delta_bar", s.fit.delta_bar},
                          {"C", s.C},
                          {"residual_radius", s.residual_radius},
                          {"fit",
                           {{"samples_used", s.fit.samples_used},
                            {"samples_outside_region", s.fit.samples_outside},
                            {"rms_residual", s.fit.rms_residual},
                            {"ridge", s.fit.ridge},
                            {"ridge_tried", tried},
                            {"solver", s.fit.solver_report}}},
                          {"tracking", DecayToJson(s.tracking)},
                          {"full", DecayToJson(s.full)},
                          {"ideal", DecayToJson(s.ideal)}};
  };
  return {{"ran", true},
          {"bound", BoundKindName(r.bound)},
          {"runs", runs},
          {"position", sub(r.position)},
          {"attitude", sub(r.attitude)}};
}

}  // namespace ftq::verify
