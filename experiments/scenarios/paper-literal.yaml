# The paper's Section IV exactly as printed: Table 1 gains and NO thrust-direction safeguard.
# At the 20 s corner the velocity error jumps by about 1 m/s, the position loop commands
# Ũz + g < 0, eq. (3) then picks the wrong pitch sign and the vehicle diverges (SPEC §4).
# ftquad reports that as status "diverged" with its time and cause.
name: paper-literal
controller:
  safeguard: false
trajectory:
  type: paper
simulation:
  t_end: 50
  dt: 0.001
