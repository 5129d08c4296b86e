// Study files: which plant parameters are uncertain, which disturbances act, and what counts as a
// success (docs/montecarlo-reference.md documents every key).
//
// An uncertain parameter p of the truth model is drawn per sample as
//   relative:  p = p_nominal · (1 + δ)      absolute:  p = p_nominal + δ
// with δ = spread · z and z a standardised draw:
//   uniform:   z ~ U[−1, 1)                  (δ spans ±spread; standard deviation spread/√3)
//   normal:    z ~ N(0, 1) truncated to |z| ≤ truncate, by redrawing
//              (standard deviation spread · sqrt(1 − 2 c φ(c) / (2Φ(c) − 1)), c = truncate).
// The controller keeps the nominal model (`controller_model: nominal`, the default), so the
// perturbation is a model error it does not know of; `controller_model: truth` hands it the
// perturbed mass and inertia instead (isolating the disturbances).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ftq/params.h"
#include "ftq/simulate.h"

namespace ftq::robustness {

enum class Distribution { kUniform, kNormal };
inline constexpr std::array<const char*, 2> kDistributionNames{"uniform", "normal"};

/// The truth-model fields a study may perturb, in the order their draws are taken from a sample's
/// generator (the canonical order: the order of keys in the file does not change any sample).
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
  /// Number of draws (columns of samples.csv) this parameter contributes: 1 or 3.
  int draws() const;
};

/// A sample succeeds when it did not diverge, every bound holds (metric ≤ bound) and the
/// required settling happened.
struct SuccessCriteria {
  std::vector<std::pair<int, double>> bounds;  ///< (index into MetricTable(), upper bound)
  bool position_settled = false;
  bool attitude_settled = false;
};

enum class ControllerModel { kNominal, kTruth };
inline constexpr std::array<const char*, 2> kControllerModelNames{"nominal", "truth"};

struct Study {
  std::string name = "study";
  std::string file;                     ///< where it was read from (for the replay command)
  long long samples = 1000;             ///< default of --samples, ≥ 1
  std::uint64_t seed = 1;               ///< default of --seed
  std::vector<UncertainParameter> uncertain;  ///< in canonical order, at most one per field
  /// The truth model before perturbation: the scenario's plant with the study's `plant:` section
  /// applied on top (fixed model errors, actuator limits, gyro model, constant wind).
  PlantParams plant;
  /// The scenario's disturbances with the study's `disturbances:` section on top. Its seed is not
  /// used: every sample's noise comes from NoiseSeed(seed) and stream = sample index.
  DisturbanceParams disturbances;
  ControllerModel controller_model = ControllerModel::kNominal;
  SuccessCriteria success;
  SettlingTolerances settling;
  int worst_count = 10;                 ///< worst samples listed in report.json, ≥ 0
  int worst_metric = 1;                 ///< index into MetricTable() ranking the worst; 1 = max_position_error
  long long chunk_size = 1024;          ///< samples simulated per SimulateBatch call, ≥ 1
};

/// Reads a study. `nominal` is the scenario the study perturbs (its plant and disturbances are the
/// starting values of the `plant:` and `disturbances:` sections, and relative spreads of a zero
/// nominal value are rejected). Throws ConfigError "file:line: key = value: reason".
Study ParseStudy(const std::string& text, const std::string& file, const Scenario& nominal);
Study LoadStudy(const std::string& path, const Scenario& nominal);

/// The seed of every sample's disturbance processes, derived from the study seed so that the
/// noise and the parameter draws (Rng(seed, index)) are different streams. < 2^53, so that it is
/// exact as DisturbanceParams::seed (a double).
std::uint64_t NoiseSeed(std::uint64_t seed);

}  // namespace ftq::robustness
