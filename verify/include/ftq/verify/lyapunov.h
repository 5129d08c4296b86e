// Empirical check of inequality (41), V̇ ≤ −ρ̃_h V^μ − ρ_l V^ν + C, along simulated runs
// (issue 5, item 6), for the attitude subsystem (Z1, Z2, θ̂, ρ gains, a) and its position analogue
// (ξ1, ξ2, ϑ̂, λ gains, ã).
//
// What the recording holds and what it does not. A Recording row has the 12 plant states, p_d, the
// unfiltered Θ_d and the applied U1..U4, but not the 12 controller states (ϑ̂, θ̂, ζ1, ζ2) and not
// Z2 = Ω − α1 or ξ2 = v − α2. The check therefore
//  1. re-runs the controller's own ODE along the recorded plant trajectory: from each recorded row
//     (plant state) and the reconstructed controller state, one RK4 step of the closed-loop
//     right-hand side of core (EvaluateClosedLoop<ReferenceMath>, core's Rk4Step), keeping only
//     the controller part. With record_interval = dt this is the simulator's own step restarted
//     from the recorded plant state, so the reconstruction differs from the true controller state
//     only by FastMath/ReferenceMath rounding; it is compared with the run's final_state
//     (`controller_state_error`) and the recomputed Θ_d with the recorded one
//     (`desired_attitude_error`), and both are reported;
//  2. reads ξ1, ξ2 = v − α2 (eq. 42) and Z1, Z2 = Ω − α1 (eq. 18) from core's ControlOutput: the
//     values the controller computed, not a second copy of the law;
//  3. estimates the unknown functions each network stands for by central differences on the
//     recorded grid: attitude f_j = ż2_j − U_{j+1}/J_j (eq. 26: S1F2 + Bτ − α̇1, with J the
//     controller's model), position f_i = ξ̇2_i − Ũ_i with Ũ = U1 R(Θ) e3 / m − g e3 of eq. (2)
//     at the actual attitude (the analogue Λ2 F_uc − α̇2);
//  4. fits each network by least squares (Ceres, eq. 7): min_W Σ (S(X_k) W − f_k)² + λ N ‖W‖² over
//     the samples whose input X = (e1, e2) lies in Ω_z = [−R, R]², with the 5 × 5 centres and width of
//     core; θ_j = ‖W_j‖², δ̄ = max over samples with every axis in Ω_z of ‖f − S W‖ (the vector of
//     the three axes, as ‖δ2(X)‖ ≤ δ̄2 in eq. 26); C = ResidualConstant, radius = ResidualRadius;
//  5. evaluates V along the runs, V̇ by central differences, and counts the samples outside the
//     residual set where V̇ exceeds the right-hand side of (41) (and, stricter, −ρ̃_h V^μ − ρ_l V^ν).
// V comes in two forms: "tracking" = ½‖e1‖² + ½‖e2‖² (what the issue asks for), and "full" =
// tracking + ½ Σ_j (θ_j − θ̂_j)²/β_j, the V2 of (38) with the fitted θ_j and the reconstructed
// estimates. Limits: the fitted θ_j, δ̄ hold on the sampled part of Ω_z only (the paper's W* is a
// minimax weight on a compact set, here a least-squares estimate on samples); V̇ is a difference
// quotient at the record interval; a zero-order-hold controller (control_rate > 0) is not supported.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

#include "ftq/closed_loop.h"
#include "ftq/fixed_time_bound.h"
#include "ftq/simulate.h"
#include "ftq/verify/settling.h"
#include "ftq/verify/settling_study.h"

namespace ftq::verify {

/// One subsystem along one run, at every recorded instant.
struct SubsystemSeries {
  std::vector<double> t;
  std::vector<Vec3> e1, e2;   ///< (ξ1, ξ2) or (Z1, Z2)
  std::vector<Vec3> estimate; ///< ϑ̂ or θ̂ (reconstructed)
  std::vector<Vec3> unknown;  ///< f by central differences; zero at the first and last instant
};

struct RunReconstruction {
  long long sample = -1;   ///< Monte-Carlo index
  bool complete = false;   ///< the run reached t_end (else it diverged)
  SubsystemSeries position, attitude;
  double controller_state_error = 0.0;  ///< max |reconstructed − final_state| over the 12 controller states
  double desired_attitude_error = 0.0;  ///< max |Θ_d recomputed − Θ_d recorded| [rad]
};

/// Requires a recording at record_interval = dt and control_rate = 0 (throws std::invalid_argument).
RunReconstruction Reconstruct(const Instance& instance, const TrajectorySpec& trajectory,
                              const SimOptions& sim, const Recording& recording,
                              const InstanceResult& result);

struct RbfFit {
  std::array<std::array<double, 25>, 3> weights{};  ///< W_j, nodes in core's centre order
  Vec3 theta{};             ///< θ_j = ‖W_j‖²
  double delta_bar = 0.0;   ///< δ̄
  long long samples_used = 0;     ///< fit samples inside Ω_z (summed over the axes)
  long long samples_outside = 0;  ///< fit samples outside Ω_z (summed over the axes)
  double rms_residual = 0.0;      ///< over the fit samples
  std::string solver_report;      ///< Ceres' one-line summary of the worst axis
  double ridge = 0.0;             ///< λ used
};
/// Fits the three networks of one subsystem on the series of every run (every fit_stride-th
/// interior instant) with ridge weight λ = `ridge`.
RbfFit FitNetworks(const std::vector<const SubsystemSeries*>& series, const LyapunovOptions& options,
                   double ridge);

/// Inequality (41) along the runs, for one form of V.
struct DecayCheck {
  long long points = 0;             ///< interior instants of every run
  long long outside_residual = 0;   ///< V > residual radius
  long long violations = 0;         ///< outside and V̇ > −ρ̃_h V^μ − ρ_l V^ν + C
  long long violations_without_c = 0;  ///< outside and V̇ > −ρ̃_h V^μ − ρ_l V^ν
  long long violations_in_region = 0;  ///< violations whose input lies in Ω_z on every axis
  long long points_in_region = 0;
  /// The largest V̇ − (−ρ̃_h V^μ − ρ_l V^ν + C) outside the residual set (when outside_residual > 0).
  double worst_excess = 0.0;
  long long worst_sample = -1;
  double worst_t = 0.0, worst_v = 0.0, worst_vdot = 0.0, worst_bound = 0.0;
  /// Per run: first time from which V stays ≤ the residual radius (SPEC §6 on V), or not reached.
  struct RunInSet {
    long long sample = -1;
    SettlingResult in_set;  ///< time [s] relative to t_start
  };
  std::vector<RunInSet> runs;
};

/// What CheckDecay needs besides the series: the bound's constants and the form of V.
struct DecaySpec {
  SubsystemBound bound;       ///< ρ̃_h, ρ_l
  /// The reading of Lemma 4 checked (SPEC §5a): printed ρ̃_h, or the corrected one (corrected and
  /// tight share it; C then includes the switching term of (22)).
  BoundKind kind = BoundKind::kPrinted;
  double C = 0.0;             ///< C of (37), of `kind`
  double residual_radius = 0.0;
  double mu = 1.01, nu = 0.99;
  Vec3 theta{};               ///< fitted θ_j (full form only)
  Vec3 beta{1.0, 1.0, 1.0};   ///< adaptation gains β_j (full form only)
  bool full = false;          ///< false: V = ½‖e1‖² + ½‖e2‖²; true: + ½ Σ (θ_j − θ̂_j)²/β_j
  double fit_radius = 3.0;    ///< Ω_z, to split violations by region
  double t_start = 0.0;
};
/// Inequality (41) at every interior instant of every series; `samples` names the runs.
DecayCheck CheckDecay(const std::vector<const SubsystemSeries*>& series,
                      const std::vector<long long>& samples, const DecaySpec& spec);

struct SubsystemLyapunov {
  RbfFit fit;                      ///< the fit with the smallest C among the ridge values tried
  std::vector<std::pair<double, double>> ridge_tried;  ///< (λ, C) of every fit tried
  double C = 0.0, residual_radius = 0.0;
  /// (41) with the fitted C outside the residual set, for V tracking and full; and `ideal`: the
  /// tracking V against the decay alone (C = 0, residual radius 0), what (41) would demand with
  /// perfect networks, at every instant with V > 0.
  DecayCheck tracking, full, ideal;
};

struct LyapunovReport {
  bool ran = false;
  std::string skipped;  ///< why not, when !ran
  std::vector<RunReconstruction> runs;  ///< series cleared after the check; errors kept
  BoundKind bound = BoundKind::kPrinted;  ///< the reading of Lemma 4 checked: options.bound
  SubsystemLyapunov position, attitude;
};

/// Re-simulates `options.lyapunov.runs` samples spread over the initial position error (quantiles
/// of the Monte-Carlo outcomes), reconstructs, fits and checks.
LyapunovReport RunLyapunovCheck(const VerifyProblem& p, const OutcomeStore& monte_carlo);
nlohmann::json LyapunovReportToJson(const LyapunovReport& r);

}  // namespace ftq::verify
