# tuned by ftquad tune --tuning /work/wt/lead/experiments/tuning/paper.tuning.yaml: cost 19.301813401498684 (start 84.36739257425404)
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
  rho11: [2.7375620944393124, 2.7375620944393124, 2.7375620944393124]
  rho12: [0.14539013208270563, 0.14539013208270563, 0.14539013208270563]
  rho21: [12.319798510845317, 12.319798510845317, 12.319798510845317]
  rho22: [13.509462541838062, 13.509462541838062, 13.509462541838062]
  lambda11: [0.46273374555770846, 0.46273374555770846, 0.46273374555770846]
  lambda12: [1.3334665186099888, 1.3334665186099888, 1.3334665186099888]
  lambda21: [6.9617945079078121, 6.9617945079078121, 6.9617945079078121]
  lambda22: [3.6512499296312786, 3.6512499296312786, 3.6512499296312786]
  beta_att: [1.5276442368661172, 1.5276442368661172, 1.5276442368661172]
  beta_pos: [0.10000000000000001, 0.10000000000000001, 0.10000000000000001]
  mu: 1.7556584423293904
  nu: 0.79514031291916487
  eps1: 0.3100613531169551
  eps2: 0.011588980082768638
  a: 1.160519595297173
  a_tilde: 6.7954445115454112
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
