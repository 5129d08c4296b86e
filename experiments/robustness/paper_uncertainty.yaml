# The paper flight (Section IV, 50 s at dt = 1 ms, safeguard on) under model error, constant wind,
# gusts, random body torque and sensor noise, with the paper's ideal actuators (no motor limits;
# paper_saturation.yaml adds them). The controller keeps the nominal model (Table 1 mass and
# inertia); every spread is the truth model's departure from it.
# docs/montecarlo-reference.md documents every key.
name: paper-flight-uncertainty
samples: 10000
seed: 1
controller_model: nominal
uncertain:
  mass: {distribution: uniform, relative: 0.2}                # payload: ±20 %
  inertia: {distribution: uniform, relative: 0.2}             # per axis, ±20 %
  drag_coefficient: {distribution: uniform, relative: 0.5}    # ±50 %
  thrust_coefficient: {distribution: normal, relative: 0.05}  # propeller C_T, σ 5 %
  torque_coefficient: {distribution: normal, relative: 0.1}   # C_Q, σ 10 %
  rotor_inertia: {distribution: uniform, relative: 0.3}       # J_rz (gyroscopic torque)
  wind_force: {distribution: normal, absolute: [0.15, 0.15, 0.05]}  # constant wind force [N]
disturbances:
  gust_sigma: [0.05, 0.05, 0.02]    # Dryden-type gust force, σ [N] (m g = 4.9 N)
  gust_time_constant: 1.0           # [s]
  torque_sigma: 0.0005              # random body torque σ [N m]
  torque_time_constant: 0.1         # [s]
  noise_position: 0.002             # [m]
  noise_velocity: 0.005             # [m/s]
  noise_attitude: 0.001             # [rad]
  noise_body_rates: 0.005           # [rad/s]
success:
  # the desired position jumps by 4.26 m at t = 30 s (SPEC §3); the nominal flight peaks at 4.48 m
  max_position_error: 5.0
  rms_position_error: 1.5
worst: {count: 10, metric: rms_position_error}
