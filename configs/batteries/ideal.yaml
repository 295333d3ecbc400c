# The ideal source of the paper's model: the motor's own figure voltage, no resistance.
#
# With the open-loop controller this battery gives eq. (19)'s torque-speed line again (to rounding:
# tests/physics/test_drive.py), through the electrical model (currents, Joule losses) instead of the
# paper's torque law. `voltage` left unset means "the motor profile's voltage".
name: ideal
description: ideal voltage source at the motor's figure voltage, no internal resistance
source: Casarez & Fearing, eq. (19) (full voltage, no supply losses)
internal_resistance: 0 ohm
