# Verify options: the fixed-time claim itself. 21 shells of initial position error on a log grid
# from 1 cm to 100 m (5 per decade), 100 directions each, nothing else offset: t_s should stay below
# T_max however large |xi1(0)| is.
samples: 2100
seed: 2
sampling:
  mode: sobol
  position: [0, 0, 0]
  velocity: [0, 0, 0]
  attitude: [0, 0, 0]
  body_rates: [0, 0, 0]
  shells: 21
  shell_min: 0.01
  shell_max: 100
settling:
  position: 0.05
  attitude: 0.02
falsification:
  starts: 4
  evaluations: 40
lyapunov:
  runs: 4
