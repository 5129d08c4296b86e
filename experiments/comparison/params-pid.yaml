# pid (SPEC §7): six free gains, from the documented defaults (attitude gains tied over the axes)
parameters:
  kp_pos: {lower: 0.3,  upper: 30,   scale: log}
  kd_pos: {lower: 0.3,  upper: 20,   scale: log}
  ki_pos: {lower: 0.01, upper: 5,    scale: log}
  kp_att: {lower: 20,   upper: 4000, scale: log, initial: 400}
  kd_att: {lower: 2,    upper: 200,  scale: log, initial: 36}
  ki_att: {lower: 0,    upper: 20,   scale: linear}
