# A small tuning run for the Python tests: two free gains, a two-plant set, 8 + 4 evaluations.
parameters:
  lambda11: {lower: 5, upper: 60, scale: log}
  lambda21: {lower: 5, upper: 60, scale: log}
cost:
  weights: {ise_position: 1, max_tilt: 10}
scenario_set:
  seed: 3
  plant: {count: 2, mass: 0.1}
algorithm:
  seed: 1
  stages:
    - {name: GN_DIRECT_L, max_evaluations: 8}
    - {name: LN_BOBYQA, max_evaluations: 4, initial_step: 0.05}
