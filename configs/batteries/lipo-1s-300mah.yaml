# The paper's supply: a single-cell 300 mAh lithium-polymer battery.
#
# Casarez & Fearing, section III.A: "The robot is powered by a single cell 300 mAh LiPo battery
# (Lectron Pro)". PUBLISHED there: one cell, 300 mAh. The open-circuit voltage is the LiPo cell's
# nominal 3.7 V (4.2 V full, about 3.7 V over most of the discharge), which is also the voltage the
# paper gives its tail motor's figures at (section II.C: "at a voltage of 3.7 V"), so this battery with
# no resistance is exactly the ideal source of the paper's model.
#
# ASSUMED (unknown; the value taken and why):
#   internal_resistance: 0.3 ohm. Everything in series between the cell and the motor terminals: the
#   cell itself, its leads and connector, the board's wiring and the motor driver's switches. Neither
#   the paper nor the maker gives any of them. Small single-cell packs of a few hundred mAh are
#   typically a few tenths of an ohm including their leads, and a small H-bridge adds on-resistance of
#   the same order; 0.3 ohm is taken for the sum. With the paper motor's assumed 4.0 ohm winding this
#   lowers the stall torque by 7 % (R / (R + R_b)); `--set battery.internal_resistance=...` tries others.
#
# The open-circuit voltage is held constant over a maneuver: a swing draws well under 1 J against the
# cell's ~4,000 J (300 mAh x 3.7 V), so its state of charge does not change.
name: lipo-1s-300mah
description: single-cell 300 mAh LiPo (the paper's Lectron Pro), 3.7 V nominal
source: Casarez & Fearing, section III.A (1S, 300 mAh); LiPo nominal cell voltage 3.7 V
voltage: 3.7 V
internal_resistance: 0.3 ohm
capacity: 300 mA*h
published: [capacity]
assumed: [internal_resistance]
