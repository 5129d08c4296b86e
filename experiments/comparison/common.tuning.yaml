# The part of the tuning problem every controller shares (experiments/comparison/run appends it to
# params-<controller>.yaml): the same cost, the same scenario set (the paper flight with the nominal
# plant and 7 perturbed truth models, same seed) and the same budget (BUDGET, POLISH replace the
# evaluation counts). Reference: docs/tuning-reference.md.
cost:
  weights:
    ise_position: 1              # m^2 s
    ise_attitude: 1              # rad^2 s
    control_effort_torque: 0.01  # N^2 m^2 s
    max_tilt: 10                 # rad
  divergence_penalty: 1000
scenario_set:
  seed: 2024
  plant:
    count: 8
    mass: 0.1
    inertia: [0.1, 0.1, 0.1]
    drag_coefficient: 0.2
    wind_force: [0.1, 0.1, 0.05]
algorithm:
  seed: 1
  stages:
    - {name: GN_DIRECT_L, max_evaluations: @BUDGET@}
    - {name: LN_BOBYQA, max_evaluations: @POLISH@, initial_step: 0.05}
