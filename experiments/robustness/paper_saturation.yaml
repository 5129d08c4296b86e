# paper_uncertainty.yaml plus motor saturation: every rotor speed squared is clamped to
# [0, max_rotor_speed²] and the plant receives the U1..U4 the clamped speeds produce (a real rotor
# cannot spin at an imaginary speed), with max_rotor_speed itself uncertain. The controller keeps
# the nominal model. docs/montecarlo-reference.md documents every key.
name: paper-flight-saturation
samples: 10000
seed: 1
controller_model: nominal
uncertain:
  mass: {distribution: uniform, relative: 0.2}
  inertia: {distribution: uniform, relative: 0.2}
  drag_coefficient: {distribution: uniform, relative: 0.5}
  thrust_coefficient: {distribution: normal, relative: 0.05}
  torque_coefficient: {distribution: normal, relative: 0.1}
  rotor_inertia: {distribution: uniform, relative: 0.3}
  max_rotor_speed: {distribution: uniform, relative: 0.1}     # motor limit ±10 % around 400 rad/s
  wind_force: {distribution: normal, absolute: [0.15, 0.15, 0.05]}
plant:
  actuator_limits: true
  max_rotor_speed: 400        # [rad/s]; hover needs about 174
disturbances:
  gust_sigma: [0.05, 0.05, 0.02]
  gust_time_constant: 1.0
  torque_sigma: 0.0005
  torque_time_constant: 0.1
  noise_position: 0.002
  noise_velocity: 0.005
  noise_attitude: 0.001
  noise_body_rates: 0.005
success:
  max_position_error: 5.0
  rms_position_error: 1.5
worst: {count: 10, metric: rms_position_error}
