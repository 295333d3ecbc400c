# tailright optimize examples/optimize.yaml --out build/optimize.parquet
# The paper robot's tail length and motor (the whole catalog) for the fastest worst-case settle
# time over three Table II surfaces against the least added mass (tail + motor), physical maneuver.
robot: velociroach
surfaces: [wood, polystyrene, loose-rocks]
flight: physical
variables:
  tail.length: {from: 5 cm, to: 15 cm}
  motor: {choice: catalog}          # or a list of profile names
objectives:
  - {minimize: worst.settle_time_ms}
  - {minimize: added_mass_g}
constraints: [righted_all]
trials: 200
seed: 1
