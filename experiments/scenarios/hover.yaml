# Regulation to a set-point 1 m above the start: the smallest closed-loop example.
# Table 1's position gains (λ11 = λ21 = 21) ask for ~24 m/s per metre of error; on a 1 m step that
# commands 64 g of thrust, overshoots by 9 m and then falls at the safeguard's κ g thrust floor.
# This file uses gentler position gains (attitude gains stay Table 1's), max thrust ≈ 25 N.
name: hover
gains:
  lambda11: 5
  lambda21: 5
  lambda12: 1
  lambda22: 1
trajectory:
  type: setpoint
  position: [0, 0, 1]
simulation:
  t_end: 10
