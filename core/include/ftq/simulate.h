// Simulation of the closed loop: one instance on the reference path, or N instances on the batched
// structure-of-arrays path spread over cores with TBB. Both run the same driver (BlockRunner in
// core/src/block_runner.h) on the same equations (closed_loop.h, baselines.h); they differ in the
// lane type and the numerical policy.
//
// Integration (SPEC §4): classical RK4, stage times t_k, t_k + dt/2, t_k + dt with t_k = t_0 + k·dt.
// With controller.control_rate > 0 the controller runs as a zero-order hold (SPEC §4): at each tick
// it computes U and its state derivatives, holds U, and forward-Eulers its states by T_c; the RK4
// stages between ticks integrate the plant alone (docs/departures.md).
// Metrics are accumulated on the fly at the step start t_k (left Riemann sums over [t_0, t_end));
// maxima include t_end. A diverged instance stops at the step where a check fails; its metrics cover
// [t_0, t_div) and it never writes a non-finite value.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftq/closed_loop.h"
#include "ftq/params.h"

namespace ftq {

enum class Status { kOk, kDiverged };

enum class DivergenceCause {
  kNone,
  kNonFinite,       ///< a state or control became NaN or infinite
  kAttitudeLimit,   ///< |φ| or |θ| reached the divergence angle (value: the angle, deg)
  kPositionError,   ///< ‖ξ1‖ exceeded max_position_error (value: ‖ξ1‖, m)
  kArcsinDomain,    ///< the eq. (3) arcsin argument left [−1, 1] (U1 = 0 or worse)
};

struct Metrics {
  double ise_position = 0;         ///< ∫‖ξ1‖² dt [m² s]
  double iae_position = 0;         ///< ∫‖ξ1‖ dt [m s]
  double itae_position = 0;        ///< ∫(t − t0)‖ξ1‖ dt [m s²]
  double rms_position = 0;         ///< sqrt(ISE / duration) [m]
  double max_position = 0;         ///< max ‖ξ1‖ [m]
  double ise_attitude = 0;         ///< ∫‖Z1‖² dt [rad² s]
  double iae_attitude = 0;         ///< ∫‖Z1‖ dt [rad s]
  double itae_attitude = 0;        ///< ∫(t − t0)‖Z1‖ dt [rad s²]
  double rms_attitude = 0;         ///< [rad]
  double max_attitude = 0;         ///< [rad]
  double control_effort_thrust = 0;  ///< ∫U1² dt [N² s]
  double control_effort_torque = 0;  ///< ∫‖(U2, U3, U4)‖² dt [N² m² s]
  double max_thrust = 0;           ///< max U1 [N]
  double max_tilt = 0;             ///< max acos(cφ cθ) [rad]
  double duration = 0;             ///< time the sums cover [s]
  /// Settling (SPEC §6), sampled at every step t_k: the first t_s such that the error norm is ≤ the
  /// tolerance of BatchProblem::settling for every sample in [t_s, t_end]; NaN-free: t_start when it
  /// never exceeded; `*_settled` is false when the last sample still exceeds (or the run diverged).
  double settling_time_position = 0;   ///< [s] (absolute time, not relative to t_start)
  double settling_time_attitude = 0;   ///< [s]
  bool position_settled = true;
  bool attitude_settled = true;
};

/// Tolerances for the on-the-fly settling times (SPEC §6): ‖ξ1‖ ≤ position [m], ‖Z1‖ ≤ attitude
/// [rad]. Free to compute: the driver only remembers the last step that exceeded them.
struct SettlingTolerances {
  double position = 0.05;  ///< δ_pos [m], > 0
  double attitude = 0.02;  ///< δ_att [rad], > 0
  void Validate(const std::string& prefix = "settling") const;
};

struct InstanceResult {
  Status status = Status::kOk;
  double diverged_at = 0;  ///< [s], meaningful when status == kDiverged
  DivergenceCause cause = DivergenceCause::kNone;
  double cause_value = 0;  ///< the offending value (see DivergenceCause)
  Metrics metrics;
  std::array<double, kStateSize> final_state{};  ///< last state that passed every check
  bool diverged() const { return status == Status::kDiverged; }
};

/// "roll/pitch reached 89.0 deg" and the like; empty for kNone.
std::string DescribeCause(const InstanceResult& r, const SimOptions& sim);
const char* CauseName(DivergenceCause c);

/// One recorded sample, the columns of trajectory.csv:
/// t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,xd,yd,zd,phid,thetad,psid,U1,U2,U3,U4
inline constexpr int kRecordColumns = 23;
using RecordRow = std::array<double, kRecordColumns>;
extern const char* const kRecordHeader;
struct Recording {
  int instance = -1;
  std::vector<RecordRow> rows;
};

/// One closed loop to simulate: its own plant, gains, options and initial state.
struct Instance {
  PlantParams plant;  ///< the truth model that is integrated
  /// The plant the controller believes in (its mass and inertia enter eqs. (3) and (31)); absent =
  /// the truth model. Uncertainty studies perturb `plant` and keep the nominal here.
  std::optional<PlantParams> controller_model;
  Gains gains;     ///< ftbnn gains (controller.type = ftbnn)
  PidGains pid;    ///< pid gains (controller.type = pid)
  Se3Gains se3;    ///< se3 gains (controller.type = se3)
  ControllerOptions controller;  ///< controller.type selects the law (SPEC §7)
  InitialState initial;  ///< vartheta_hat, theta_hat: ftbnn only (the other laws start at 0)
  int trajectory = 0;  ///< index into BatchProblem::trajectories
  DisturbanceParams disturbances;  ///< random processes; their seed is disturbances.seed
  std::uint64_t noise_stream = 0;  ///< stream index of this instance's processes (e.g. sample index)
  const PlantParams& model() const { return controller_model ? *controller_model : plant; }
};

struct BatchProblem {
  SimOptions simulation;
  std::vector<TrajectorySpec> trajectories{TrajectorySpec{}};
  std::vector<Instance> instances;
  std::vector<int> record;  ///< instance indices whose trajectories are recorded
  SettlingTolerances settling;
  /// Throws FieldError naming "instances[i].field" for the first invalid value.
  void Validate() const;
};

struct BatchOptions {
  int threads = 0;  ///< worker threads; 0 = all cores. Results do not depend on it.
  /// When set and true, blocks not yet started are skipped (their results stay default): lets a
  /// caller (the Python module on Ctrl-C) stop a long batch within one block's flight.
  const std::atomic<bool>* cancel = nullptr;
};

struct BatchResult {
  std::vector<InstanceResult> instances;
  std::vector<Recording> recordings;  ///< in the order of BatchProblem::record
};

/// The batched path: instances are grouped in blocks of kLanes (of one vector register's worth
/// when that spreads a small batch better over the threads); each block is one task that flies its
/// lanes over the whole horizon (state and parameters stay in L1). Blocks never interact and every
/// lane computes the same bits at either block width, so the result is bit-identical for any
/// thread count. docs/performance.md: speed, accuracy against SimulateReference, memory.
BatchResult SimulateBatch(const BatchProblem& problem, const BatchOptions& options = {});

/// Memory of the batched path per instance [bytes]: one block of kLanes instances (state, RK4
/// scratch, parameters, metric sums, result pointers) over kLanes. `with_noise` adds what a block
/// with random disturbances also keeps (the processes and the step's held exogenous values).
/// Nothing else is touched per step and nothing is allocated.
std::size_t BatchBytesPerInstance(bool with_noise = false);

/// The reference path: one instance, T = double, ReferenceMath.
InstanceResult SimulateReference(const Instance& instance, const TrajectorySpec& trajectory,
                                 const SimOptions& sim, Recording* recording = nullptr,
                                 const SettlingTolerances& settling = {});

/// The instance and problem a scenario file describes.
Instance InstanceFromScenario(const Scenario& s);
BatchProblem ProblemFromScenario(const Scenario& s, bool record = true);

}  // namespace ftq
