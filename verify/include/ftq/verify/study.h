// Study files: which plant parameters are uncertain, which disturbances act, and what counts as a
// success (docs/montecarlo-reference.md documents every key).
//
// An uncertain parameter p of the truth model is drawn per sample as
//   relative:  p = p_nominal · (1 + δ)      absolute:  p = p_nominal + δ
// with δ = spread · z and z a standardised draw:
//   uniform:   z = 2U − 1 ∈ (−1, 1)          (δ spans ±spread; standard deviation spread/√3)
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

#include "ftq/monte_carlo.h"
#include "ftq/params.h"
#include "ftq/simulate.h"

namespace ftq::robustness {

// The perturbation model's types live with the engine (ftq/monte_carlo.h).
using ftq::ControllerModel;
using ftq::Distribution;
using ftq::FieldInfo;
using ftq::FieldValues;
using ftq::InfoOf;
using ftq::kControllerModelNames;
using ftq::kDistributionNames;
using ftq::kUncertainFieldCount;
using ftq::NoiseSeed;
using ftq::UncertainField;
using ftq::UncertainFields;
using ftq::UncertainParameter;

/// A sample succeeds when it did not diverge, every bound holds (metric ≤ bound) and the
/// required settling happened.
struct SuccessCriteria {
  std::vector<std::pair<int, double>> bounds;  ///< (index into MetricTable(), upper bound)
  bool position_settled = false;
  bool attitude_settled = false;
};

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

}  // namespace ftq::robustness
