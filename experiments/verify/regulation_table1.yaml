# Regulation to the origin with the paper's Table 1 gains (mu = 1.01, nu = 0.99, every k = 21 or 3,
# beta = 7): the verifier's default problem, 20 s horizon. T_max of Lemma 4 is 4388.8 s for both
# subsystems (ftquad bound --scenario this file), so a run that does not settle within 20 s is
# inconclusive, never a violation. max_position_error is raised from 100 m so that the 100 m shell
# of experiments/verify/shells.yaml starts inside the simulator's domain.
name: regulation-table1
trajectory:
  type: setpoint
  position: [0, 0, 0]
simulation:
  t_end: 20
  max_position_error: 1000
