# Control case, not in the issue: Table 1 attitude gains and mu, nu, but position gains an order of
# magnitude below them (lambda11 = 2, lambda21 = 4, lambda12 = lambda22 = 1), so that the inner
# attitude loop is faster than the outer position loop. Table 1's equal bandwidths (21 and 21)
# make the hover equilibrium unstable (experiments/verify/REPORT.md); this set shows what the
# verifier reports when the closed loop does converge. T_max: position 4455 s, attitude 4389 s.
name: regulation-separated
gains:
  lambda11: 2
  lambda21: 4
  lambda12: 1
  lambda22: 1
trajectory:
  type: setpoint
  position: [0, 0, 0]
simulation:
  t_end: 20
  max_position_error: 1000
