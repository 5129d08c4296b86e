# The paper's Section IV as ftquad runs it by default (the built-in scenario): Table 1 plant and
# gains, the piecewise trajectory of SPEC §3, and the thrust-direction safeguard of SPEC §4 on.
# Every key is documented in docs/scenario-reference.md; absent keys keep these same defaults.
name: paper
plant:
  mass: 0.5
  gravity: 9.806
  inertia: [4.6235e-3, 4.6235e-3, 6.2546e-3]
  rotor_inertia: 6.0354e-5
  thrust_coefficient: 4.0298e-5
  torque_coefficient: 3.531e-7
  arm_length: 0.2
  drag_coefficient: 5.623e-4
  gyro: signed
  actuator_limits: false
gains:
  rho11: 21
  rho12: 3
  rho21: 21
  rho22: 3
  lambda11: 21
  lambda12: 3
  lambda21: 21
  lambda22: 3
  beta_att: 7
  beta_pos: 7
  mu: 1.01
  nu: 0.99
  eps1: 0.1
  eps2: 0.1
  a: 1
  a_tilde: 1
pid:  # used with controller.type: pid (SPEC §7)
  kp_pos: 4
  kd_pos: 3
  ki_pos: 0.5
  kp_att: [400, 400, 100]
  kd_att: [36, 36, 18]
  ki_att: 0
se3:  # used with controller.type: se3 (SPEC §7)
  kx: 2
  kv: 1.5
  kr: [1.85, 1.85, 0.6]
  komega: [0.17, 0.17, 0.11]
controller:
  type: ftbnn
  network: true
  switching: component
  safeguard: true
  kappa: 0.1
  tilt_max: 0.6
  filter_bandwidth: 60
  control_rate: 0
trajectory:
  type: paper
initial:
  position: [0, 0, 0]
  velocity: [0, 0, 0]
  attitude: [0, 0, 0]
  body_rates: [0, 0, 0]
simulation:
  t_end: 50
  dt: 0.001
  record_interval: 0.01
