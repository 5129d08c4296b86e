# tuned by ftquad tune --tuning /work/wt/lead/experiments/tuning/paper.tuning.yaml: cost 19.325885588993092 (start 8176.976729562341)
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
  rho11: [0.65306632847658852, 0.65306632847658852, 0.65306632847658852]
  rho12: [0.10086507556628095, 0.10086507556628095, 0.10086507556628095]
  rho21: [18.949498991800901, 18.949498991800901, 18.949498991800901]
  rho22: [14.270810793913965, 14.270810793913965, 14.270810793913965]
  lambda11: [0.3676813247400138, 0.3676813247400138, 0.3676813247400138]
  lambda12: [1.4272892357914175, 1.4272892357914175, 1.4272892357914175]
  lambda21: [7.0110843074938565, 7.0110843074938565, 7.0110843074938565]
  lambda22: [3.3594168140366216, 3.3594168140366216, 3.3594168140366216]
  beta_att: [5.1986252823206325, 5.1986252823206325, 5.1986252823206325]
  beta_pos: [2.5122659753757595, 2.5122659753757595, 2.5122659753757595]
  mu: 1.7483147223812281
  nu: 0.79775648040509983
  eps1: 0.37188447832138499
  eps2: 0.011450606396394827
  a: 1.0567250623685849
  a_tilde: 6.8773321846959234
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
