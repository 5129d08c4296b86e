# Tunes Table 1's gains on the paper's Section IV flight (50 s, dt = 1 ms, safeguard on), robustly:
# the nominal plant plus 15 perturbed plants (mass, inertia, drag, a small constant wind) fly in the
# 16 lanes of one batched block (ftq::kLanes), so the set costs no more wall time than the nominal
# flight alone.
# Reference: docs/tuning-reference.md.  Run: experiments/tuning/run
parameters:
  rho11:    {lower: 0.2,   upper: 200,   scale: log}
  rho12:    {lower: 0.03,  upper: 30,    scale: log}
  rho21:    {lower: 2,     upper: 200,   scale: log}
  rho22:    {lower: 0.3,   upper: 30,    scale: log}
  lambda11: {lower: 0.1,   upper: 100,   scale: log}
  lambda12: {lower: 0.03,  upper: 30,    scale: log}
  lambda21: {lower: 0.5,   upper: 100,   scale: log}
  lambda22: {lower: 0.3,   upper: 30,    scale: log}
  beta_att: {lower: 0.1,   upper: 300,   scale: log}
  beta_pos: {lower: 0.1,   upper: 300,   scale: log}
  mu:       {lower: 1.001, upper: 1.9,   scale: linear}
  nu:       {lower: 0.6,   upper: 0.999, scale: linear}
  # The switching widths of eqs. (19), (43): how close to a sign function the law gets near zero
  # (smaller: sharper, a stiffer right-hand side), and with the corrected C (SPEC 5a) the size of
  # the residual set. Default 0.1 (SPEC 4).
  eps1:     {lower: 0.005, upper: 1,     scale: log}
  eps2:     {lower: 0.005, upper: 1,     scale: log}
  a:        {lower: 0.05,  upper: 20,    scale: log}
  a_tilde:  {lower: 0.05,  upper: 20,    scale: log}
cost:
  weights:
    ise_position: 1            # m^2 s
    ise_attitude: 1            # rad^2 s
    control_effort_torque: 0.01  # N^2 m^2 s
    max_tilt: 10               # rad
  divergence_penalty: 1000
scenario_set:
  seed: 2024
  plant:
    count: 16                  # nominal + 15 perturbed truth models; the controller keeps Table 1's
    mass: 0.1
    inertia: [0.1, 0.1, 0.1]
    drag_coefficient: 0.2
    wind_force: [0.1, 0.1, 0.05]
algorithm:
  seed: 1
  stages:
    - {name: GN_DIRECT_L, max_evaluations: 200}
    - {name: LN_BOBYQA, max_evaluations: 100, initial_step: 0.05}
refine:                      # Levenberg-Marquardt on the sampled position and attitude errors
  enabled: true
  max_iterations: 3
  sample_interval_s: 0.05
  step: 0.002
  initial_trust_region_radius: 1
