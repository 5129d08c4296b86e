# tuned by ftquad tune --tuning /work/main/experiments/tuning/paper.tuning.yaml: cost 19.198289930566464 (start 8176.976729562341)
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
  rho11: [0.6502380758907641, 0.6502380758907641, 0.6502380758907641]
  rho12: [0.060161840078534562, 0.060161840078534562, 0.060161840078534562]
  rho21: [15.887700207611216, 15.887700207611216, 15.887700207611216]
  rho22: [17.924999715868115, 17.924999715868115, 17.924999715868115]
  lambda11: [0.85424760662126631, 0.85424760662126631, 0.85424760662126631]
  lambda12: [0.87101905285785042, 0.87101905285785042, 0.87101905285785042]
  lambda21: [7.7990617260073183, 7.7990617260073183, 7.7990617260073183]
  lambda22: [3.1469419609795293, 3.1469419609795293, 3.1469419609795293]
  beta_att: [5.4860870675938509, 5.4860870675938509, 5.4860870675938509]
  beta_pos: [76.778490812904053, 76.778490812904053, 76.778490812904053]
  mu: 1.5692816139981822
  nu: 0.78558007916820494
  eps1: 0.10000000000000001
  eps2: 0.10000000000000001
  a: 6.8817517702401165
  a_tilde: 7.1413077615122011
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
