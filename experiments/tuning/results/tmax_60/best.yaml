# tuned by ftquad tune --tuning /work/main/experiments/tuning/paper.tuning.yaml: cost 19.460543788362273 (start 10584.922338214214)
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
  rho11: [0.51289875417253517, 0.51289875417253517, 0.51289875417253517]
  rho12: [0.38875864275399874, 0.38875864275399874, 0.38875864275399874]
  rho21: [90.710978777690812, 90.710978777690812, 90.710978777690812]
  rho22: [13.369141276309007, 13.369141276309007, 13.369141276309007]
  lambda11: [0.35571128929754381, 0.35571128929754381, 0.35571128929754381]
  lambda12: [1.5741560050785952, 1.5741560050785952, 1.5741560050785952]
  lambda21: [0.77064715148115037, 0.77064715148115037, 0.77064715148115037]
  lambda22: [2.735344674177496, 2.735344674177496, 2.735344674177496]
  beta_att: [4.3761406415779946, 4.3761406415779946, 4.3761406415779946]
  beta_pos: [5.9227977221843897, 5.9227977221843897, 5.9227977221843897]
  mu: 1.7183725713893525
  nu: 0.80488341180282974
  eps1: 0.10000000000000001
  eps2: 0.10000000000000001
  a: 0.13394771449226187
  a_tilde: 6.3515388561194248
controller:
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
