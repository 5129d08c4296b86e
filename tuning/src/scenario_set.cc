#include "ftq/tuning/scenario_set.h"

#include <cmath>

#include "ftq/random.h"
#include "ftq/yaml_fields.h"

namespace ftq::tuning {
namespace {

void Jitter(Vec3& v, const Vec3& half_width, Rng& rng) {
  for (int i = 0; i < 3; ++i) v[i] += rng.Uniform(-half_width[i], half_width[i]);
}

double Scaled(double value, double relative, Rng& rng) {
  return value * (1.0 + rng.Uniform(-relative, relative));
}

bool Nominal(bool include_nominal, int k) { return include_nominal && k == 0; }

}  // namespace

int ScenarioSetSpec::size() const {
  const int n_traj = trajectories ? static_cast<int>(trajectories->size()) : 1;
  return n_traj * initial.count * plant.count;
}

InitialState SampleInitial(const InitialState& nominal, const InitialPerturbation& p,
                           std::uint64_t seed, int k) {
  InitialState s = nominal;
  if (Nominal(p.include_nominal, k)) return s;
  Rng rng(seed, 2 * static_cast<std::uint64_t>(k));
  Jitter(s.position, p.position, rng);
  Jitter(s.velocity, p.velocity, rng);
  Jitter(s.attitude, p.attitude, rng);
  Jitter(s.body_rates, p.body_rates, rng);
  return s;
}

PlantParams SamplePlant(const PlantParams& nominal, const PlantPerturbation& p, std::uint64_t seed,
                        int k) {
  PlantParams s = nominal;
  if (Nominal(p.include_nominal, k)) return s;
  Rng rng(seed, 2 * static_cast<std::uint64_t>(k) + 1);
  s.mass = Scaled(s.mass, p.mass, rng);
  for (int i = 0; i < 3; ++i) s.inertia[i] = Scaled(s.inertia[i], p.inertia[i], rng);
  s.rotor_inertia = Scaled(s.rotor_inertia, p.rotor_inertia, rng);
  s.thrust_coefficient = Scaled(s.thrust_coefficient, p.thrust_coefficient, rng);
  s.torque_coefficient = Scaled(s.torque_coefficient, p.torque_coefficient, rng);
  s.drag_coefficient = Scaled(s.drag_coefficient, p.drag_coefficient, rng);
  Jitter(s.wind_force, p.wind_force, rng);
  Jitter(s.body_torque, p.body_torque, rng);
  return s;
}

ScenarioSet BuildScenarioSet(const Scenario& base, const ScenarioSetSpec& spec) {
  ScenarioSet set;
  set.simulation = base.simulation;
  set.trajectories = spec.trajectories ? *spec.trajectories : std::vector<TrajectorySpec>{base.trajectory};
  for (size_t t = 0; t < set.trajectories.size(); ++t) {
    for (int i = 0; i < spec.initial.count; ++i) {
      const InitialState initial = SampleInitial(base.initial, spec.initial, spec.seed, i);
      for (int p = 0; p < spec.plant.count; ++p) {
        Instance in;
        in.plant = SamplePlant(base.plant, spec.plant, spec.seed, p);
        if (!Nominal(spec.plant.include_nominal, p)) in.controller_model = base.plant;
        in.gains = base.gains;
        in.controller = base.controller;
        in.initial = initial;
        in.trajectory = static_cast<int>(t);
        const std::string label = "trajectory " + std::to_string(t) + ", initial " +
                                  std::to_string(i) + ", plant " + std::to_string(p);
        try {
          in.plant.Validate("plant");
          in.initial.Validate("initial");
        } catch (const FieldError& e) {
          throw ConfigError("scenario_set", "scenario_set",
                            "scenario_set: sample (" + label + ") is not a valid scenario: " + e.what());
        }
        // A start beyond the divergence angle would "diverge" at t_0 and teach the tuner nothing.
        const double limit = base.simulation.divergence_angle_deg * M_PI / 180.0;
        if (std::fabs(initial.attitude[0]) >= limit || std::fabs(initial.attitude[1]) >= limit) {
          throw ConfigError("scenario_set", "scenario_set.initial.attitude",
                            "scenario_set.initial.attitude: sample (" + label +
                                ") starts with |roll| or |pitch| at or beyond simulation."
                                "divergence_angle_deg = " +
                                std::to_string(base.simulation.divergence_angle_deg) + " deg");
        }
        set.instances.push_back(in);
        set.labels.push_back(label);
      }
    }
  }
  return set;
}

}  // namespace ftq::tuning
