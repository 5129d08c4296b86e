# ftbnn (SPEC §4): six free gains, from Table 1
parameters:
  rho11:    {lower: 0.2,   upper: 200,   scale: log}
  rho21:    {lower: 2,     upper: 200,   scale: log}
  lambda11: {lower: 0.1,   upper: 100,   scale: log}
  lambda21: {lower: 0.5,   upper: 100,   scale: log}
  mu:       {lower: 1.001, upper: 1.9,   scale: linear}
  nu:       {lower: 0.6,   upper: 0.999, scale: linear}
