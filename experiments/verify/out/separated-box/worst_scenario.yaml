name: regulation-separated
plant:
  mass: 0.5
  gravity: 9.8059999999999992
  inertia: [0.0046235, 0.0046235, 0.0062545999999999999]
  rotor_inertia: 6.0353999999999998e-05
  thrust_coefficient: 4.0297999999999999e-05
  torque_coefficient: 3.5310000000000001e-07
  arm_length: 0.20000000000000001
  drag_coefficient: 0.00056229999999999995
  gyro: signed
  actuator_limits: false
  max_rotor_speed: 400
  wind_force: [0, 0, 0]
  body_torque: [0, 0, 0]
gains:
  rho11: [21, 21, 21]
  rho12: [3, 3, 3]
  rho21: [21, 21, 21]
  rho22: [3, 3, 3]
  lambda11: [2, 2, 2]
  lambda12: [1, 1, 1]
  lambda21: [4, 4, 4]
  lambda22: [1, 1, 1]
  beta_att: [7, 7, 7]
  beta_pos: [7, 7, 7]
  mu: 1.01
  nu: 0.98999999999999999
  eps1: 0.10000000000000001
  eps2: 0.10000000000000001
  a: 1
  a_tilde: 1
pid:
  kp_pos: [4, 4, 4]
  kd_pos: [3, 3, 3]
  ki_pos: [0.5, 0.5, 0.5]
  kp_att: [400, 400, 100]
  kd_att: [36, 36, 18]
  ki_att: [0, 0, 0]
se3:
  kx: [2, 2, 2]
  kv: [1.5, 1.5, 1.5]
  kr: [1.8500000000000001, 1.8500000000000001, 0.59999999999999998]
  komega: [0.17000000000000001, 0.17000000000000001, 0.11]
controller:
  type: ftbnn
  network: true
  switching: component
  safeguard: true
  kappa: 0.10000000000000001
  tilt_max: 0.59999999999999998
  filter_bandwidth: 60
  control_rate: 0
trajectory:
  type: setpoint
  position: [0, 0, 0]
  yaw: 0
  radius: 1
  angular_rate: 0.5
  climb_rate: 0
initial:
  position: [1, -1, 1]
  velocity: [0.5, -0.5, 0.5]
  attitude: [0.29999999999999999, 0.29999999999999999, -0.24447028888714462]
  body_rates: [-0.44210724507004268, -0.24112478693926093, 0.18565747883445427]
  vartheta_hat: [0, 0, 0]
  theta_hat: [0, 0, 0]
simulation:
  t_start: 0
  t_end: 20
  dt: 0.001
  record_interval: 0.01
  max_position_error: 1000
  divergence_angle_deg: 89
disturbances:
  seed: 1
  gust_sigma: [0, 0, 0]
  gust_time_constant: 1
  torque_sigma: [0, 0, 0]
  torque_time_constant: 0.10000000000000001
  noise_position: [0, 0, 0]
  noise_velocity: [0, 0, 0]
  noise_attitude: [0, 0, 0]
  noise_body_rates: [0, 0, 0]
