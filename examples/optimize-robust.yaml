# Robust design (issue 14): the tail length and motor most likely to right the robot on rocks whose
# friction is uncertain, against the fastest settle (the catalog's motors all weigh 10 g, so added
# mass would not separate the designs). Each design is a Monte-Carlo evaluation: 16 trials
# per surface, the friction coefficients (and the rough ground's terrain seed) drawn per trial, the
# same draws for every design (common random numbers).
#   tailright optimize examples/optimize-robust.yaml --out robust.parquet
robot: velociroach
surfaces: [fixed-rocks, loose-rocks]
flight: physical
variables:
  tail.length: {from: 5 cm, to: 15 cm}
  motor: {choice: catalog}
objectives:
  - {maximize: worst.success_ci_low}
  - {minimize: worst.settle_time_ms}     # the mean over the successful trials
constraints:
  - {success_probability: 0.5}
uncertain:
  surface.mu_tail: {dist: normal, mean: 1.2, std: 0.12}
  surface.mu_body: {dist: uniform, low: 0.3, high: 0.4}
samples: 16
uncertain_seed: 7
trials: 80
seed: 1
