# tuned by ftquad tune --tuning /work/wt/lead/experiments/tuning/paper.tuning.yaml: cost 30.59528167709727 (start 12782.146915550433)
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
  rho11: [9.6874939156737483, 9.6874939156737483, 9.6874939156737483]
  rho12: [20.287720676139429, 20.287720676139429, 20.287720676139429]
  rho21: [11.954659358093508, 11.954659358093508, 11.954659358093508]
  rho22: [5.1376637624816128, 5.1376637624816128, 5.1376637624816128]
  lambda11: [2.3008167387501475, 2.3008167387501475, 2.3008167387501475]
  lambda12: [3.4058557631887081, 3.4058557631887081, 3.4058557631887081]
  lambda21: [7.9700794356332931, 7.9700794356332931, 7.9700794356332931]
  lambda22: [2.2303949941662382, 2.2303949941662382, 2.2303949941662382]
  beta_att: [26.631354681346842, 26.631354681346842, 26.631354681346842]
  beta_pos: [19.520283818278042, 19.520283818278042, 19.520283818278042]
  mu: 1.8827879944681345
  nu: 0.68201502320015495
  eps1: 0.075076719809933704
  eps2: 0.045120297787108993
  a: 1.3217718222356929
  a_tilde: 0.94832154617846776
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
