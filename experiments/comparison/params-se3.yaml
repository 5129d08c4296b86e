# se3 (SPEC §7): four free gains, from the documented defaults (attitude gains tied over the axes)
parameters:
  kx:     {lower: 0.2,  upper: 30, scale: log}
  kv:     {lower: 0.1,  upper: 20, scale: log}
  kr:     {lower: 0.1,  upper: 20, scale: log, initial: 1.85}
  komega: {lower: 0.01, upper: 2,  scale: log, initial: 0.17}
