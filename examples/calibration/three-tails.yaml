# Calibrate your robot (docs/tutorials/calibrate-your-robot.md):
#   tailright calibrate examples/calibration/three-tails.yaml --out fit.yaml
# Three prototypes of one robot (7, 9 and 12 cm tails), ten trials each on a wood board, driven by the swing
# PID from the 1S LiPo. Fitted on the 7 and 9 cm tails: the shell's friction on this board and the motor's
# stall torque under load; the 12 cm tail is held out and predicted. The data are synthetic
# (make_synthetic.py says how they were made and at which values).
robot: velociroach
options: {flight: physical, controller: swing}
experiments:
  - name: tail-7cm
    surface: wood
    set: {tail.length: 7 cm}
    trials: data/tail-7cm.csv
  - name: tail-9cm
    surface: wood
    set: {tail.length: 9 cm}
    trials: data/tail-9cm.csv
  - name: tail-12cm
    surface: wood
    set: {tail.length: 12 cm}
    trials: data/tail-12cm.csv
parameters:
  surface.mu_body: {from: 0.2, to: 0.6}
  motor.stall_torque: {from: 20 mN*m, to: 35 mN*m}
holdout: [tail-12cm]
