// The scenario set a candidate is scored on: trajectories × initial-state perturbations ×
// plant-parameter perturbations of one base scenario (tuning_spec.h: ScenarioSetSpec): a front end
// of the Monte-Carlo engine's perturbation model (ftq/monte_carlo.h), whose draws it uses. Every
// sample is a pure function of (seed, sample index), so the set does not depend on threads and any
// instance can be rebuilt alone.
#pragma once

#include <string>
#include <vector>

#include "ftq/params.h"
#include "ftq/simulate.h"
#include "ftq/tuning/tuning_spec.h"

namespace ftq::tuning {

struct ScenarioSet {
  SimOptions simulation;
  std::vector<TrajectorySpec> trajectories;
  /// Gains are the base scenario's; a candidate replaces them. A perturbed plant keeps the
  /// scenario's plant as `controller_model`.
  std::vector<Instance> instances;
  std::vector<std::string> labels;  ///< "trajectory 0, initial 1, plant 0"
};

/// Draws initial-state sample k (k = 0 with include_nominal: the scenario's own).
InitialState SampleInitial(const InitialState& nominal, const InitialPerturbation& p,
                           std::uint64_t seed, int k);
/// Draws plant sample k (k = 0 with include_nominal: the scenario's own).
PlantParams SamplePlant(const PlantParams& nominal, const PlantPerturbation& p, std::uint64_t seed,
                        int k);

/// Throws ConfigError (naming scenario_set and the instance) when a sample is not a valid
/// scenario, e.g. a perturbed roll beyond the divergence angle.
ScenarioSet BuildScenarioSet(const Scenario& base, const ScenarioSetSpec& spec);

}  // namespace ftq::tuning
