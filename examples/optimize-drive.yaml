# tailright optimize examples/optimize-drive.yaml --out build/optimize-drive.parquet
# The tail drive (issue 12) in the design: the paper robot's tail length, motor (the whole catalog)
# and the swing controller's PID gains, run from the 1S LiPo, for the fastest worst-case settle time
# over three Table II surfaces against the least battery energy, physical maneuver.
robot: velociroach
surfaces: [wood, polystyrene, loose-rocks]
flight: physical
controller: swing                   # the PID step of the paper's experiments
battery: lipo-1s-300mah             # the paper's supply (swing names it too)
variables:
  tail.length: {from: 5 cm, to: 15 cm}
  motor: {choice: catalog}
  controller.kp: {from: 10 V/rad, to: 100 V/rad}
  controller.kd: {from: 0.1 V*s/rad, to: 0.5 V*s/rad}
objectives:
  - {minimize: worst.settle_time_ms}
  - {minimize: worst.battery_energy_J}
constraints:
  - righted_all
  - {worst.peak_current_A: {max: 2}}
trials: 120
seed: 1
