# Pololu Micro Metal Gearmotors, low-power 6 V motor (LP 6V), at the rated 6 V.
#
# PUBLISHED, every value: Pololu "Micro Metal Gearmotors" datasheet, Rev 2.0 (May 2018),
# performance summary: no-load speed (RPM), extrapolated stall torque (kg*mm, i.e. kgf*mm)
# and stall current (0.36 A, the same motor for every ratio), exact gear ratio; approximate
# weight 10 g. The 5:1 and 10:1 rows' stall torques were not legible in the copy we had,
# so those two ratios are left out rather than guessed.
#
# A lower-power alternative to the HP line for motor-size studies; it also supplies the
# per-gearbox scaling used to derive the HP 6V line (pololu-micro-metal-hp-6v.yaml).
line: pololu-micro-metal-lp-6v
source: Pololu Micro Metal Gearmotors datasheet, Rev 2.0 (May 2018), LP 6V rows
description: Pololu micro metal gearmotor, low-power 6 V precious-metal-brush motor
defaults:
  voltage: 6 V
  rated_voltage: 6 V
  stall_current: 0.36 A
  mass: 10 g
  published: [gear_ratio, voltage, rated_voltage, stall_torque, no_load_speed, stall_current, mass]
motors:
  - {name: pololu-lp-6v-30, gear_ratio: 29.86, no_load_speed: 450 rpm, stall_torque: 2.9 kgf*mm}
  - {name: pololu-lp-6v-50, gear_ratio: 51.45, no_load_speed: 270 rpm, stall_torque: 4.4 kgf*mm}
  - {name: pololu-lp-6v-75, gear_ratio: 75.81, no_load_speed: 180 rpm, stall_torque: 6.4 kgf*mm}
  - {name: pololu-lp-6v-100, gear_ratio: 100.37, no_load_speed: 130 rpm, stall_torque: 7.4 kgf*mm}
  - {name: pololu-lp-6v-150, gear_ratio: 150.58, no_load_speed: 90 rpm, stall_torque: 11 kgf*mm}
  - {name: pololu-lp-6v-210, gear_ratio: 210.59, no_load_speed: 65 rpm, stall_torque: 16 kgf*mm}
  - {name: pololu-lp-6v-250, gear_ratio: 248.98, no_load_speed: 54 rpm, stall_torque: 17 kgf*mm}
  - {name: pololu-lp-6v-298, gear_ratio: 297.92, no_load_speed: 45 rpm, stall_torque: 20 kgf*mm}
  - {name: pololu-lp-6v-1000, gear_ratio: 986.41, no_load_speed: 13 rpm, stall_torque: 55 kgf*mm}
