# tuned by ftquad tune --tuning /work/main/experiments/tuning/paper.tuning.yaml: cost 33.14266623158085 (start 12782.146915550433)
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
  rho11: [11.2846527248262, 11.2846527248262, 11.2846527248262]
  rho12: [4.6348780500841649, 4.6348780500841649, 4.6348780500841649]
  rho21: [18.269833799032579, 18.269833799032579, 18.269833799032579]
  rho22: [2.8701273646852985, 2.8701273646852985, 2.8701273646852985]
  lambda11: [2.4622059697839731, 2.4622059697839731, 2.4622059697839731]
  lambda12: [3.8555301866604532, 3.8555301866604532, 3.8555301866604532]
  lambda21: [5.9545846318865392, 5.9545846318865392, 5.9545846318865392]
  lambda22: [3.7467958221547972, 3.7467958221547972, 3.7467958221547972]
  beta_att: [31.996280431719125, 31.996280431719125, 31.996280431719125]
  beta_pos: [25.359793052529376, 25.359793052529376, 25.359793052529376]
  mu: 1.74418859014667
  nu: 0.66854417963352442
  eps1: 0.10000000000000001
  eps2: 0.10000000000000001
  a: 0.90412572394246371
  a_tilde: 1.0157158642703239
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
