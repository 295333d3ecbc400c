# Full voltage until the tail has swung its swing angle relative to the body, then the tail locks
# (the physical maneuver of issue 11; the paper's model, eq. 19, at full effort).
#
# Without a battery (the default) the motor runs on eq. (19) itself, bit for bit as before
# controllers existed; with one (--battery NAME) the electrical model gives the voltage sag, the
# current and the losses. After the lock the driver is off (no current).
name: open-loop
description: full voltage, tail lock after the swing (the paper's model)
source: Casarez & Fearing, eq. (19), section II.D
kind: open-loop
