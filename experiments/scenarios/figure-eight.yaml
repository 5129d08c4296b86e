# A figure eight (lemniscate of Gerono) at 5 m altitude, starting at its centre.
name: figure-eight
trajectory:
  type: figure_eight
  position: [0, 0, 5]
  radius: 3
  angular_rate: 0.4
initial:
  position: [0, 0, 5]
simulation:
  t_end: 40
