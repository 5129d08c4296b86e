#include "ftq/tuning/scenario_set.h"

#include <cmath>

#include "ftq/format.h"
#include "ftq/monte_carlo.h"
#include "ftq/random.h"
#include "ftq/tuning/parameter_space.h"
#include "ftq/yaml_fields.h"

namespace ftq::tuning {
namespace {

bool Nominal(bool include_nominal, int k) { return include_nominal && k == 0; }

UncertainParameter Uniform(UncertainField field, bool relative, const Vec3& spread) {
  UncertainParameter u;
  u.field = field;
  u.relative = relative;
  u.spread = spread;
  return u;
}

/// The plant perturbation as the engine's parameter model: every field drawn (a zero half-width
/// draws δ = 0), in the canonical order, uniform; forces and torques absolute.
std::vector<UncertainParameter> PlantModel(const PlantPerturbation& p) {
  using F = UncertainField;
  return {Uniform(F::kMass, true, {p.mass, 0, 0}),
          Uniform(F::kInertia, true, p.inertia),
          Uniform(F::kRotorInertia, true, {p.rotor_inertia, 0, 0}),
          Uniform(F::kThrustCoefficient, true, {p.thrust_coefficient, 0, 0}),
          Uniform(F::kTorqueCoefficient, true, {p.torque_coefficient, 0, 0}),
          Uniform(F::kDragCoefficient, true, {p.drag_coefficient, 0, 0}),
          Uniform(F::kWindForce, false, p.wind_force),
          Uniform(F::kBodyTorque, false, p.body_torque)};
}

}  // namespace

int ScenarioSetSpec::size() const {
  const int n_traj = trajectories ? static_cast<int>(trajectories->size()) : 1;
  return n_traj * initial.count * plant.count;
}

InitialState SampleInitial(const InitialState& nominal, const InitialPerturbation& p,
                           std::uint64_t seed, int k) {
  if (Nominal(p.include_nominal, k)) return nominal;
  const InitialStateSampling box{
      .position = p.position, .velocity = p.velocity, .attitude = p.attitude, .body_rates = p.body_rates};
  return ApplyOffsets(nominal, SampleOffsets(box, seed, 2 * static_cast<std::uint64_t>(k)));
}

PlantParams SamplePlant(const PlantParams& nominal, const PlantPerturbation& p, std::uint64_t seed,
                        int k) {
  if (Nominal(p.include_nominal, k)) return nominal;
  const std::vector<UncertainParameter> model = PlantModel(p);
  std::vector<double> deltas(static_cast<size_t>(DrawCount(model)));
  Rng rng(seed, 2 * static_cast<std::uint64_t>(k) + 1);
  DrawParameters(model, rng, deltas.data());
  return PerturbPlant(nominal, model, deltas.data());
}

ScenarioSet BuildScenarioSet(const Scenario& base, const ScenarioSetSpec& spec) {
  ScenarioSet set;
  set.simulation = base.simulation;
  set.trajectories = spec.trajectories ? *spec.trajectories : std::vector<TrajectorySpec>{base.trajectory};
  for (size_t t = 0; t < set.trajectories.size(); ++t) {
    for (int i = 0; i < spec.initial.count; ++i) {
      const InitialState initial = SampleInitial(base.initial, spec.initial, spec.seed, i);
      for (int p = 0; p < spec.plant.count; ++p) {
        // The scenario's gains, controller and disturbances; instance k draws its random processes
        // from stream k, so the first instance of a set with the nominal case is `ftquad simulate`.
        Instance in = InstanceFromScenario(base);
        in.plant = SamplePlant(base.plant, spec.plant, spec.seed, p);
        if (!Nominal(spec.plant.include_nominal, p)) in.controller_model = base.plant;
        in.initial = initial;
        in.trajectory = static_cast<int>(t);
        in.noise_stream = set.instances.size();
        const std::string label = "trajectory " + std::to_string(t) + ", initial " +
                                  std::to_string(i) + ", plant " + std::to_string(p);
        try {
          in.plant.Validate("plant");
          in.initial.Validate("initial");
        } catch (const FieldError& e) {
          const std::string key = "scenario_set." + e.path().substr(0, e.path().find('.'));
          throw ConfigError("scenario_set", key,
                            Violation(key, "sample (" + label + ")", std::string("a valid scenario (") + e.what() + ")"));
        }
        // A start beyond the divergence angle would "diverge" at t_0 and teach the tuner nothing.
        const double limit = base.simulation.divergence_angle_deg * M_PI / 180.0;
        if (std::fabs(initial.attitude[0]) >= limit || std::fabs(initial.attitude[1]) >= limit) {
          throw ConfigError("scenario_set", "scenario_set.initial.attitude",
                            Violation("scenario_set.initial.attitude",
                                      "sample (" + label + ") with roll = " + FormatNumber(initial.attitude[0]) +
                                          ", pitch = " + FormatNumber(initial.attitude[1]),
                                      "|roll|, |pitch| < simulation.divergence_angle_deg = " +
                                          FormatNumber(base.simulation.divergence_angle_deg) + " deg"));
        }
        set.instances.push_back(in);
        set.labels.push_back(label);
      }
    }
  }
  return set;
}

}  // namespace ftq::tuning
