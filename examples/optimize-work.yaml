# tailright optimize examples/optimize-work.yaml --out build/optimize-work.parquet
# The paper robot's tail length and motor (the whole catalog): the fastest worst-case settle time over
# three Table II surfaces against the least mean motor work, physical maneuver. Fast strong motors
# settle soonest but work hardest, slow gearboxes the reverse: a real trade-off. (examples/optimize.yaml,
# issue 14's spec, minimises the added mass instead, which is 10.8 g for every design: every catalog
# motor weighs 10 g, so its front is one design.)
robot: velociroach
surfaces: [wood, polystyrene, loose-rocks]
flight: physical
variables:
  tail.length: {from: 5 cm, to: 15 cm}
  motor: {choice: catalog}
objectives:
  - {minimize: worst.settle_time_ms}
  - {minimize: mean.motor_work_J}
constraints: [righted_all]
trials: 200
seed: 1
