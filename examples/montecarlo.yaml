# Monte-Carlo over uncertain inputs (issue 13): how likely each tail length rights the robot on
# fixed rocks when the friction coefficients are uncertain.
#   tailright sweep examples/montecarlo.yaml --out montecarlo.parquet
# writes every trial to montecarlo.parquet and the per-design summary (success probability with
# its Wilson 95 % interval, righting and settle time statistics) to montecarlo.summary.parquet.
model: terrestrial
robot: velociroach
surface: fixed-rocks
options:
  flight: physical
axes:
  tail.length: [7 cm, 9 cm, 12 cm]
uncertain:
  surface.mu_tail: {dist: normal, mean: 1.2, std: 0.12}
  surface.mu_body: {dist: uniform, low: 0.3, high: 0.4}
samples: 64
seed: 7
