# A climbing helix of radius 2 m (the project's own trajectory, not in the paper).
name: helix
trajectory:
  type: helix
  position: [0, 0, 0]
  radius: 2
  angular_rate: 0.5
  climb_rate: 0.2
initial:
  position: [2, 0, 0]
simulation:
  t_end: 30
