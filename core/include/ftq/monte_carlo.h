// One Monte-Carlo engine for every study that flies many perturbed copies of one scenario: verify's
// settling study, montecarlo's robustness studies and tuning's scenario sets are front ends of it.
//
// The perturbation model is declared (MonteCarloModel): an initial-state offset (box, Sobol or
// shells), uncertain truth-plant parameters with their distributions, and the disturbance streams.
// Sample i is a pure function of (seed, i) — DrawSample — whatever the number of samples, threads,
// chunks or MPI ranks; RunMonteCarlo flies any range [begin, end) of sample indices in chunks
// through SimulateBatch (TBB) and hands every (draw, result) to a sink in index order as each chunk
// completes: the engine keeps one chunk, never a per-sample buffer, so memory does not grow with N.
// Ranges are the MPI shard hook (experiments/ftquad/mpi_shard.h splits [0, N) across ranks; the
// core knows nothing of MPI).
//
// Draws of sample i, all from one generator Rng(seed, i), in this order:
//   1. the initial-state offset Δ = (Δp, Δv, ΔΘ, ΔΩ) ∈ R^12 (when `initial` is declared):
//        a unit point u ∈ (−1, 1)^12:
//          uniform: u_d = 2 U_d − 1, U_d = UnitFromBits of the d-th 64-bit draw (53 bits, centred in
//                   their cell, so U ∈ (0, 1) and u never reaches ±1);
//          sobol:   point i + 1 of the 12-dimensional Sobol sequence (Joe–Kuo direction numbers,
//                   Boost's sobol engine), randomised by a digital shift (XOR of every coordinate's
//                   64 bits with a mask drawn from Rng(seed, kSobolShiftStream)); point 0 (all zeros
//                   before the shift) is skipped. Takes nothing from Rng(seed, i).
//        box mode (shells = 0): Δ_d = u_d h_d, h = the half-widths (position, velocity, attitude,
//        body_rates).
//        shell mode (shells = K > 0): sample i belongs to shell k = i mod K with radius
//        r_k = shell_min (shell_max / shell_min)^(k/(K−1)) (r_0 = shell_min for K = 1); the position
//        offset is Δp = r_k g/‖g‖ with g_d = √2 erf⁻¹(u_d) (uniform direction on the sphere); the
//        other 9 offsets are drawn from their boxes as in box mode.
//   2. every uncertain parameter in canonical UncertainField order, one draw per axis (or one for
//      all three): δ = spread · z with
//        uniform: z = 2 U − 1 (U as above: the same unit draw as the initial state)
//        normal:  z ~ N(0, 1) (Box–Muller) truncated to |z| ≤ truncate by redrawing,
//      and the truth value p = p_nominal (1 + δ) (relative) or p_nominal + δ (absolute).
//   3. the disturbance processes inside the simulator: seed `disturbances.seed`, stream i
//      (Instance::noise_stream).
// A tuning scenario set takes its initial-state and plant samples k from streams 2k and 2k + 1
// (DrawOffsets, DrawParameters), the same functions.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftq/params.h"
#include "ftq/random.h"
#include "ftq/simulate.h"

namespace ftq {

// ---- initial state -------------------------------------------------------------------------------

enum class SampleMode { kUniform, kSobol };
inline constexpr std::array<const char*, 2> kSampleModeNames{"uniform", "sobol"};

inline constexpr int kOffsetDims = 12;  ///< Δp, Δv, ΔΘ, ΔΩ
using OffsetVector = std::array<double, kOffsetDims>;
/// Names of the 12 offsets, the column names of samples.csv.
extern const std::array<const char*, kOffsetDims> kOffsetNames;

struct InitialStateSampling {
  SampleMode mode = SampleMode::kUniform;
  Vec3 position{1.0, 1.0, 1.0};    ///< half-widths of Δp [m], ≥ 0
  Vec3 velocity{0.5, 0.5, 0.5};    ///< half-widths of Δv [m/s], ≥ 0
  Vec3 attitude{0.3, 0.3, 0.3};    ///< half-widths of ΔΘ [rad], ≥ 0
  Vec3 body_rates{0.5, 0.5, 0.5};  ///< half-widths of ΔΩ [rad/s], ≥ 0
  int shells = 0;                  ///< K ≥ 0; 0 = box mode, K > 0 = shell mode
  double shell_min = 0.01;         ///< r_0 [m], > 0
  double shell_max = 100.0;        ///< r_{K−1} [m], ≥ shell_min
  /// Throws FieldError ("sampling.position") naming the field, the value and the rule.
  void Validate(const std::string& prefix = "sampling") const;
  /// The 12 half-widths; in shell mode the position entries are shell_max (the box that contains
  /// every shell).
  OffsetVector HalfWidths() const;
};

/// The unit point of sample `index`; uniform mode takes 12 draws from `rng`.
OffsetVector UnitSample(const InitialStateSampling& s, std::uint64_t seed, std::uint64_t index, Rng& rng);
/// The offsets of sample `index`; uniform mode takes 12 draws from `rng` (= Rng(seed, index) for
/// a sample of a study).
OffsetVector DrawOffsets(const InitialStateSampling& s, std::uint64_t seed, std::uint64_t index, Rng& rng);
/// The offsets of sample `index` alone (its own Rng(seed, index)).
OffsetVector SampleOffsets(const InitialStateSampling& s, std::uint64_t seed, std::uint64_t index);
/// Shell of sample `index` (−1 in box mode) and the radius of shell k [m].
int ShellOf(const InitialStateSampling& s, std::uint64_t index);
double ShellRadius(const InitialStateSampling& s, int shell);
/// base + Δ (ϑ̂(0), θ̂(0) are kept).
InitialState ApplyOffsets(const InitialState& base, const OffsetVector& offsets);

// ---- plant parameters ----------------------------------------------------------------------------

enum class Distribution { kUniform, kNormal };
inline constexpr std::array<const char*, 2> kDistributionNames{"uniform", "normal"};

/// The truth-model fields a study may perturb, in the order their draws are taken (the canonical
/// order: the order of keys in a file does not change any sample).
enum class UncertainField {
  kMass,
  kInertia,
  kRotorInertia,
  kThrustCoefficient,
  kTorqueCoefficient,
  kArmLength,
  kDragCoefficient,
  kMaxRotorSpeed,
  kWindForce,
  kBodyTorque,
};
inline constexpr int kUncertainFieldCount = 10;

/// How a field may be perturbed: its key, unit, whether it is a 3-vector, and the sign rule the
/// perturbed value must keep (PlantParams::Validate).
struct FieldInfo {
  UncertainField field;
  const char* key;
  const char* unit;
  bool vector;
  enum Sign { kPositive, kNonNegative, kAny } sign;
};
const std::array<FieldInfo, kUncertainFieldCount>& UncertainFields();
const FieldInfo& InfoOf(UncertainField f);
/// The value(s) of a field inside a plant: one double, or the three of a vector field.
double* FieldValues(PlantParams& plant, UncertainField f);
const double* FieldValues(const PlantParams& plant, UncertainField f);

struct UncertainParameter {
  UncertainField field = UncertainField::kMass;
  Distribution distribution = Distribution::kUniform;
  bool relative = true;     ///< δ is a fraction of the nominal value; false: δ in the field's unit
  Vec3 spread{0, 0, 0};     ///< uniform: half-width; normal: σ. Scalars use spread[0]. ≥ 0
  double truncate = 3.0;    ///< normal only: |z| ≤ truncate [σ], > 0
  bool per_axis = true;     ///< 3-vector fields: one draw per axis; false: one draw for all three
  std::string where;        ///< "file:line" of the entry, for messages
  /// Number of draws this parameter takes: 1 or 3.
  int draws() const;
};
/// Total draws of a parameter list.
int DrawCount(const std::vector<UncertainParameter>& parameters);
/// δ of every draw, in order, from `rng`; `deltas` has DrawCount(parameters) entries.
void DrawParameters(const std::vector<UncertainParameter>& parameters, Rng& rng, double* deltas);
/// `nominal` with every parameter perturbed by its draws (δ = 0 leaves a value bit-identical).
PlantParams PerturbPlant(const PlantParams& nominal, const std::vector<UncertainParameter>& parameters,
                         const double* deltas);

// ---- the model and the engine --------------------------------------------------------------------

enum class ControllerModel { kNominal, kTruth };
inline constexpr std::array<const char*, 2> kControllerModelNames{"nominal", "truth"};

/// A seed for disturbance processes derived from a study seed, so that they and the parameter
/// draws Rng(seed, index) are different streams; < 2^53, exact as DisturbanceParams::seed.
std::uint64_t NoiseSeed(std::uint64_t seed);

struct MonteCarloModel {
  Scenario nominal;          ///< gains, trajectory, initial state, simulation options, plant
  std::uint64_t seed = 1;
  std::optional<InitialStateSampling> initial;  ///< absent: every sample starts at nominal.initial
  std::vector<UncertainParameter> parameters;   ///< in canonical order, at most one per field
  std::optional<PlantParams> truth_plant;       ///< before perturbation; absent: nominal.plant
  /// kNominal: the controller keeps nominal.plant as its model (the perturbation is a model error
  /// it does not know of); kTruth: it is handed the perturbed plant.
  ControllerModel controller_model = ControllerModel::kNominal;
  std::optional<DisturbanceParams> disturbances;  ///< absent: nominal.disturbances
  SettlingTolerances settling;
  long long chunk = 1024;    ///< samples per SimulateBatch call, ≥ 1
};

/// What sample `index` drew: everything needed to rebuild it alone.
struct SampleDraw {
  std::uint64_t index = 0;  ///< also the stream of its disturbance processes
  OffsetVector offsets{};   ///< zero without an initial-state model
  int shell = -1;           ///< −1 in box mode or without an initial-state model
  std::vector<double> deltas;  ///< one per parameter draw
};

/// The pure function (seed, index) → draws.
SampleDraw DrawSample(const MonteCarloModel& m, std::uint64_t index);
/// The instance of a draw (for the draw of any offsets, e.g. a falsifier's, set its fields).
Instance SampleInstance(const MonteCarloModel& m, const SampleDraw& d);
/// One batch of instances (no recording) with the model's settling tolerances.
BatchProblem SampleBatch(const MonteCarloModel& m, const std::vector<SampleDraw>& draws);

/// Receives every sample of a run, in index order, as its chunk completes.
using SampleSink = std::function<void(const SampleDraw& draw, const InstanceResult& result)>;

struct EngineOptions {
  int threads = 0;  ///< TBB worker threads per SimulateBatch call; 0 = all cores
  /// Called after every chunk with the number of samples of this call finished so far.
  std::function<void(long long done)> progress;
};

/// Flies samples [begin, end) in chunks of m.chunk and sinks them; returns max(begin, end). The
/// results do not depend on threads, chunking or range boundaries: [0, k) then [k, n) sink the
/// bytes of [0, n).
long long RunMonteCarlo(const MonteCarloModel& m, long long begin, long long end,
                        const EngineOptions& options, const SampleSink& sink);

}  // namespace ftq
