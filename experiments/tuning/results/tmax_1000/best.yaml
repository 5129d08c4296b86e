# tuned by ftquad tune --tuning /work/wt/lead/experiments/tuning/paper.tuning.yaml: cost 19.313627226091445 (start 4958.100904694141)
name: paper-tuned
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
  rho11: [0.84694073463620489, 0.84694073463620489, 0.84694073463620489]
  rho12: [0.11075202135594614, 0.11075202135594614, 0.11075202135594614]
  rho21: [17.510196927664676, 17.510196927664676, 17.510196927664676]
  rho22: [14.135772361883539, 14.135772361883539, 14.135772361883539]
  lambda11: [0.38706203555563312, 0.38706203555563312, 0.38706203555563312]
  lambda12: [1.4110089820727016, 1.4110089820727016, 1.4110089820727016]
  lambda21: [6.8887432019109003, 6.8887432019109003, 6.8887432019109003]
  lambda22: [3.4270314866841156, 3.4270314866841156, 3.4270314866841156]
  beta_att: [3.7353329069516317, 3.7353329069516317, 3.7353329069516317]
  beta_pos: [0.24234631090732894, 0.24234631090732894, 0.24234631090732894]
  mu: 1.7439675854698324
  nu: 0.79811003169220507
  eps1: 0.33958052625281354
  eps2: 0.011280904684244175
  a: 1.0553398310046054
  a_tilde: 7.579869094503092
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
  type: paper
  position: [0, 0, 0]
  yaw: 0
  radius: 1
  angular_rate: 0.5
  climb_rate: 0
initial:
  position: [0, 0, 0]
  velocity: [0, 0, 0]
  attitude: [0, 0, 0]
  body_rates: [0, 0, 0]
  vartheta_hat: [0, 0, 0]
  theta_hat: [0, 0, 0]
simulation:
  t_start: 0
  t_end: 50
  dt: 0.001
  record_interval: 0.01
  max_position_error: 100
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
