# tailright optimize examples/optimize-gear-ratio.yaml --out build/optimize-gear-ratio.parquet
# Issue 14's done-when problem: the paper robot's tail length, motor (the whole catalog) and gear
# ratio (each catalog motor re-geared, Motor.with_gear_ratio) for the fastest worst-case settle
# time over the seven Table II surfaces (the default surfaces), physical maneuver.
robot: velociroach
flight: physical
variables:
  tail.length: {from: 5 cm, to: 15 cm}
  motor: {choice: catalog}
  motor.gear_ratio: {from: 5, to: 300, log: true}
objectives:
  - {minimize: worst.settle_time_ms}
constraints: [righted_all]
trials: 300
seed: 1
