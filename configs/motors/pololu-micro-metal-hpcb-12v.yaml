# Pololu Micro Metal Gearmotors, high-power 12 V motor with carbon brushes (HPCB 12V), at 12 V.
# PUBLISHED, every value, from Pololu's product pages ("no-load performance" and "stall
# extrapolation" at 12 V): 75:1 is pololu.com product 5215, 100:1 is product 3052.
# Only the two ratios whose pages we could read are listed. Pololu: same speed and torque
# as the HP/HPCB 6V motor at 6 V, at half the current; these anchor the derived HP 6V line.
line: pololu-micro-metal-hpcb-12v
source: Pololu product pages (HPCB 12V micro metal gearmotors)
description: Pololu micro metal gearmotor, high-power 12 V carbon-brush motor
defaults:
  voltage: 12 V
  rated_voltage: 12 V
  stall_current: 0.75 A
  mass: 10 g
  published: [gear_ratio, voltage, rated_voltage, stall_torque, no_load_speed, stall_current, mass]
motors:
  - {name: pololu-hpcb-12v-75, gear_ratio: 75.81, no_load_speed: 450 rpm, stall_torque: 1.0 kgf*cm}
  - {name: pololu-hpcb-12v-100, gear_ratio: 100.37, no_load_speed: 330 rpm, stall_torque: 1.3 kgf*cm}
