# Table II, calibrated on wood and predicted elsewhere (issue 24; the report's section
# "Calibrated on wood, predicted elsewhere"):
#   tailright calibrate examples/calibration/table2-wood.yaml --out fit.yaml
# The experiments' drive: the swing PID from the 1S LiPo (configs/controllers/swing.yaml), the physical
# maneuver. What the paper does not give and is fitted here: the series resistance of the battery, leads
# and driver (configs/batteries/lipo-1s-300mah.yaml assumes 0.3 ohm). Wood's one measured mean can fix one
# number; the motor's stall current in use (assumed, configs/motors/pololu-hp-30.yaml) is held at its
# profile value, and the friction coefficients are Table II's. The other surfaces are predicted, not fitted;
# on the rocks each prediction is a Monte-Carlo experiment over assumed rough profiles (a terrain seed per
# trial). The report's section builds this file's content in code
# (tailright.reproduction.calibration.table2_experiments; a test holds the two equal).
robot: velociroach
options: {flight: physical, controller: swing}
experiments:
- name: wood
  surface: wood
  righting_time_ms: {mean: 274, sd: 7.71, n: 10}
  successes: 10/10
- name: polystyrene
  surface: polystyrene
  righting_time_ms: {mean: 264, sd: 15.8, n: 10}
  successes: 10/10
- name: tile
  surface: tile
  righting_time_ms: {mean: 336, sd: 51.7, n: 10}
  successes: 10/10
- name: low-pile-carpet
  surface: low-pile-carpet
  options: {initial_slip: 12.5 cm/s}
  righting_time_ms: {mean: 259, sd: 41.3, n: 10}
  successes: 10/10
- name: high-pile-carpet
  surface: high-pile-carpet
  options: {initial_slip: 12.5 cm/s}
  righting_time_ms: {mean: 256, sd: 35.0, n: 10}
  successes: 10/10
- name: fixed-rocks
  surface: fixed-rocks
  options: {initial_slip: 12.5 cm/s}
  righting_time_ms: {mean: 292, sd: 65.8, n: 9}
  successes: 9/10
  uncertain:
    surface.terrain_seed: {dist: integers, low: 0, high: 1000000}
  samples: 5
  seed: 2017
- name: loose-rocks
  surface: loose-rocks
  options: {initial_slip: 12.5 cm/s}
  righting_time_ms: {mean: 358, sd: 138, n: 8}
  successes: 8/10
  uncertain:
    surface.terrain_seed: {dist: integers, low: 0, high: 1000000}
  samples: 5
  seed: 2017
parameters:
  battery.internal_resistance: {from: 0 ohm, to: 3 ohm}
holdout: [polystyrene, tile, low-pile-carpet, high-pile-carpet, fixed-rocks, loose-rocks]
fit: {draws: 60}
