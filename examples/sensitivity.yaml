# tailright sensitivity examples/sensitivity.yaml --out build/sensitivity.parquet
# Which of five inputs decides the paper robot's righting time on wood (paper flight rule)?
# Each range is roughly ±20-25 % around the paper robot (Table I) and wood (Table II): tail length 9 cm,
# tail mass 0.8 g, mu_body 0.4, mu_tail 0.5, stall torque 29.5 mN*m. Every point of the design rights
# (the weakest corner still does), so the righting time is defined everywhere.
model: terrestrial
robot: velociroach
surface: wood
options:
  flight: paper
axes:
  tail.length: {from: 7 cm, to: 11 cm}
  tail.mass: {from: 0.6 g, to: 1.0 g}
  surface.mu_body: {from: 0.3, to: 0.5}
  surface.mu_tail: {from: 0.4, to: 0.6}
  motor.stall_torque: {from: 24 mN*m, to: 35 mN*m}
samples: 256          # SALib's base sample size N (a power of two): N (D + 2) = 1792 points
seed: 1
