# The autonomous self-righting reflex (section III.C, Figs. 10-11): while the robot is inverted, a
# pre-programmed reference "periodically swings the tail over the top of the robot", period T = 0.4 s,
# amplitude 120 deg about the vertical tail position theta_t - theta_b = 90 deg (targets -30 deg and
# 210 deg, Fig. 11's dashed lines); the tail PID follows it until the robot is upright.
#
# Our reading (the paper gives the parameters, not the waveform): the reference alternates between the
# two targets every T / 2, starting with the clockwise one (210 deg, the open-loop direction); the
# angles are measured like Fig. 8's tail angle, clockwise from the tail's initial ground-contact angle
# relative to the body (so 180 deg is the open-loop swing's target and 210 deg swings 30 deg further;
# -30 deg lifts the tail 30 deg off the ground on the other stroke). Inverted = the body's leg side up
# (cos(theta_b - slope) > 0). Once upright the PID holds the target of the swing in progress; the
# outcome rule then applies as for `swing`, and a robot that falls back is inverted again: the reflex
# swings on with the clock's reference. A decision in the inverted basin is never final; the time
# budget (`--max-time`) ends a run that never rights (not_righted, out_of_attempts).
#
# The same PID gains as `swing` (one set for every surface and controller); see swing.yaml for why.
name: reflex
description: autonomous reflex of Figs. 10-11 (T 0.4 s, 120 deg about vertical), 1S LiPo
source: Casarez & Fearing, section III.C, Figs. 10-11 (T, amplitude, targets); gains as swing.yaml
kind: reflex
kp: 40 V/rad
ki: 80 V/rad/s
kd: 0.3 V*s/rad
tolerance: 5 deg
period: 0.4 s
amplitude: 120 deg
centre: 90 deg
battery: lipo-1s-300mah
