# Regulation to the origin with mu = 5/3, nu = 3/5 (all other gains Table 1). T_max of Lemma 4 is
# 54.23 s for both subsystems, so the horizon is 60 s: a run that has not settled by then violates
# the fixed-time claim (the verdict is conclusive).
name: regulation-mu5/3-nu3/5
gains:
  mu: 1.6666666666666667
  nu: 0.6
trajectory:
  type: setpoint
  position: [0, 0, 0]
simulation:
  t_end: 60
  max_position_error: 1000
