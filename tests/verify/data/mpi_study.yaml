# The study of the 2-rank test: every kind of draw, gusts and noise, a success bound that some
# samples miss, and a chunk size that does not divide the shards (so chunks straddle differently
# on one process and on two ranks).
name: mpi-two-ranks
samples: 37
seed: 2024
chunk_size: 7
uncertain:
  mass: {distribution: uniform, relative: 0.3}
  inertia: {distribution: normal, relative: 0.2, truncate: 2}
  drag_coefficient: {relative: 0.5}
  wind_force: {distribution: normal, absolute: [0.4, 0.4, 0.1]}
disturbances:
  gust_sigma: [0.3, 0.3, 0.1]
  torque_sigma: 0.003
  noise_position: 0.005
  noise_attitude: 0.002
success:
  max_position_error: 0.07
worst: {count: 5}
