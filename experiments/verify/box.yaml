# Verify options: uniform offsets in a box around the set-point (docs/verify-reference.md).
samples: 10000
seed: 1
sampling:
  mode: uniform
  position: [1, 1, 1]        # m
  velocity: [0.5, 0.5, 0.5]  # m/s
  attitude: [0.3, 0.3, 0.3]  # rad
  body_rates: [0.5, 0.5, 0.5]  # rad/s
settling:
  position: 0.05   # m
  attitude: 0.02   # rad
statistics:
  confidence: 0.95
  epsilon: 0.01
falsification:
  starts: 4
  evaluations: 40
lyapunov:
  runs: 4
