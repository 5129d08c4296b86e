# A small robustness study for the Python tests: every kind of draw, gusts and noise, a success
# bound some samples miss, a chunk size that does not divide the samples.
name: python-small
samples: 23
seed: 7
chunk_size: 6
uncertain:
  mass: {distribution: uniform, relative: 0.3}
  inertia: {distribution: normal, relative: 0.2, truncate: 2}
  drag_coefficient: {relative: 0.5}
  wind_force: {distribution: normal, absolute: [0.4, 0.4, 0.1]}
disturbances:
  gust_sigma: [0.3, 0.3, 0.1]
  torque_sigma: 0.003
  noise_position: 0.005
success:
  max_position_error: 0.07
worst: {count: 4}
