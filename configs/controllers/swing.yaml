# The paper's open-loop righting experiments (section III.B): "Using a PID controller with feedback on
# tail position (measured with a magnetic rotary encoder), the robot applied an input voltage to swing
# its tail 180 deg clockwise." A PID on the tail angle relative to the body, reference a step of the
# swing angle (180 deg, `--swing-angle`) clockwise from the start, voltage clamped at the battery's
# terminal voltage, anti-windup by clamping (the integral is frozen while the output is held at a
# limit the error pushes it against).
#
# The paper gives no gains. ONE set, for every surface and both PID controllers, from a design rule on
# the tail alone (body held, tail in the air) with the paper's motor at 3.7 V -- its torque per volt
# g = tau_s / V = 7.97 mN m/V, its back-EMF damping tau_s / omega_nl = 0.383 mN m s/rad -- and the
# tail's inertia about its pivot J = J_t + m_t l_G,t^2 = 13.7 g cm^2. Linearised closed loop:
#   J e''' + (g kd + tau_s / omega_nl) e'' + g kp e' + g ki e = 0
#   kp = 40 V/rad:      full voltage (the swing of the open-loop model) until the tail is within about
#                       the tolerance of its target: 3.7 V / kp = 5.3 deg; natural frequency
#                       sqrt(g kp / J) = 153 rad/s;
#   kd = 0.3 V s/rad:   damping ratio (g kd + tau_s / omega_nl) / (2 J 153 rad/s) = 0.66 (a few per cent
#                       overshoot, settled in ~40 ms);
#   ki = 80 V/(rad s):  integral time kp / ki = 0.5 s, slow against the swing (it only trims a steady
#                       load; Routh: stable for ki < 9,000 V/(rad s)).
# tolerance: 5 deg: the tail counts as at its target (the hold: the lock's part in the outcome rule).
# The outcome hardly depends on these: on wood, kp 10..100 V/rad and kd 0.1..0.5 V s/rad all right at
# 215-219 ms (the battery's sag, not the PID, is what slows the swing). tests/physics/test_drive.py
# holds this closed loop to its analytic step response.
name: swing
description: PID step of the swing angle clockwise (the paper's open-loop experiments), 1S LiPo
source: Casarez & Fearing, section III.B (PID on tail position, 180 deg clockwise); gains chosen here
kind: swing
kp: 40 V/rad
ki: 80 V/rad/s
kd: 0.3 V*s/rad
tolerance: 5 deg
battery: lipo-1s-300mah
