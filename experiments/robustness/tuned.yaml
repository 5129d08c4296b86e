# Copied by the robustness experiment from experiments/tuning/results/paper/best.yaml (2026-12-12), so
# that its studies and replay commands keep working when the tuning experiment is re-run.
# tuned by ftquad tune --tuning /work/main/experiments/tuning/paper.tuning.yaml: cost 19.233972915364085 (start 86.69230234103689)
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
  rho11: [0.51953750595024406, 0.51953750595024406, 0.51953750595024406]
  rho12: [0.049913833827214503, 0.049913833827214503, 0.049913833827214503]
  rho21: [10.54685600504917, 10.54685600504917, 10.54685600504917]
  rho22: [16.392286301167683, 16.392286301167683, 16.392286301167683]
  lambda11: [0.60094511146854412, 0.60094511146854412, 0.60094511146854412]
  lambda12: [1.1114952459710155, 1.1114952459710155, 1.1114952459710155]
  lambda21: [8.0274605161037691, 8.0274605161037691, 8.0274605161037691]
  lambda22: [3.3823641067849768, 3.3823641067849768, 3.3823641067849768]
  beta_att: [0.30528731480708671, 0.30528731480708671, 0.30528731480708671]
  beta_pos: [78.246095319556161, 78.246095319556161, 78.246095319556161]
  mu: 1.7669470068760453
  nu: 0.79533885862977804
  eps1: 0.10000000000000001
  eps2: 0.10000000000000001
  a: 7.2148758328266638
  a_tilde: 8.8741521956129343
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
