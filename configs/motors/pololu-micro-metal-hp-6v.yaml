# Pololu Micro Metal Gearmotors, high-power 6 V motor with precious-metal brushes (HP 6V),
# every gear ratio Pololu sells, at the rated 6 V.
#
# PUBLISHED (Pololu "Micro Metal Gearmotors" datasheet, Rev 2.0 May 2018 / Rev 4.1 June 2019):
#   * exact gear ratios 4.995, 9.96, 29.86, 51.45, 75.81, 100.37, 150.58, 210.59, 248.98,
#     297.92 and 986.41 :1 (one gearbox family shared by all motor types; 298:1 is
#     (25/12)(34/9)(37/10)(35/13)(38/10) = 297.9238:1 per Pololu's forum);
#   * rated voltage 6 V; approximate weight 10 g (older product pages: 9.5 g).
#   * Pololu states that the HP 6V and HPCB 6V motors are identical except for their
#     brushes, and that the HPCB 6V and HPCB 12V motors give the same speed and torque at
#     their rated voltages, the 12 V one at half the current.
#
# DERIVED (the HP 6V speed/torque rows of the datasheet were not available to us; nothing
# here is invented, every number follows from published figures by the rules below):
#   * anchors: the HPCB 12V product figures at 12 V, by the equivalence above:
#       75.81:1  -> 450 RPM, 1.0 kgf*cm, 0.75 A at 12 V  (pololu.com product 5215)
#       100.37:1 -> 330 RPM, 1.3 kgf*cm, 0.75 A at 12 V  (pololu.com product 3052)
#     so HP 6V at 6 V: same speed and torque, stall current 2 x 0.75 A = 1.5 A (the motor,
#     not the gearbox, sets the stall current, so 1.5 A holds for every ratio).
#   * other ratios: the nearest anchor (75.81:1 for ratios <= 75.81, 100.37:1 above),
#     scaled by the published LP 6V figures of the same two gearboxes:
#       no_load_speed(g) = speed_anchor * LPspeed(g) / LPspeed(anchor)
#       stall_torque(g)  = torque_anchor * LPtorque(g) / LPtorque(anchor)
#     which carries each gearbox's own losses over from the LP table
#     (configs/motors/pololu-micro-metal-lp-6v.yaml holds those LP rows).
#   * 5:1 and 10:1: the LP stall torques were not available, so the torque is the 29.86:1
#     value re-geared with the 29.86:1 gearbox's efficiency (stall_torque * g / 29.86), a
#     lower bound since fewer stages lose less; speeds use the LP speeds (2500, 1300 RPM).
#   tests/profiles/test_catalog.py recomputes every derived number from these rules.
#
# Pololu's notes: stall torque and current are extrapolations; instantaneous loads above
# about 2 kgf*cm (2.5 kgf*cm for 1000:1) can damage the gearbox.
line: pololu-micro-metal-hp-6v
source: Pololu Micro Metal Gearmotors datasheet and product pages (HP 6V line)
description: Pololu micro metal gearmotor, high-power 6 V precious-metal-brush motor
defaults:
  voltage: 6 V
  rated_voltage: 6 V
  stall_current: 1.5 A
  mass: 10 g
  published: [gear_ratio, voltage, rated_voltage, mass]
motors:
  - name: pololu-hp-6v-5
    gear_ratio: 4.995
    no_load_speed: 6250 rpm
    stall_torque: 0.0758 kgf*cm
  - name: pololu-hp-6v-10
    gear_ratio: 9.96
    no_load_speed: 3250 rpm
    stall_torque: 0.151 kgf*cm
  - name: pololu-hp-6v-30
    gear_ratio: 29.86
    no_load_speed: 1125 rpm
    stall_torque: 0.453 kgf*cm
  - name: pololu-hp-6v-50
    gear_ratio: 51.45
    no_load_speed: 675 rpm
    stall_torque: 0.688 kgf*cm
  - name: pololu-hp-6v-75
    gear_ratio: 75.81
    no_load_speed: 450 rpm
    stall_torque: 1.0 kgf*cm
  - name: pololu-hp-6v-100
    gear_ratio: 100.37
    no_load_speed: 330 rpm
    stall_torque: 1.3 kgf*cm
  - name: pololu-hp-6v-150
    gear_ratio: 150.58
    no_load_speed: 228 rpm
    stall_torque: 1.93 kgf*cm
  - name: pololu-hp-6v-210
    gear_ratio: 210.59
    no_load_speed: 165 rpm
    stall_torque: 2.81 kgf*cm
  - name: pololu-hp-6v-250
    gear_ratio: 248.98
    no_load_speed: 137 rpm
    stall_torque: 2.99 kgf*cm
  - name: pololu-hp-6v-298
    gear_ratio: 297.92
    no_load_speed: 114 rpm
    stall_torque: 3.51 kgf*cm
  - name: pololu-hp-6v-1000
    gear_ratio: 986.41
    no_load_speed: 33 rpm
    stall_torque: 9.66 kgf*cm
