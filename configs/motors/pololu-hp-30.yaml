# The paper's tail motor: Pololu 30:1 high-power (HP) micro metal gearmotor,
# run from the robot's single-cell LiPo at 3.7 V.
#
# Casarez & Fearing, Table I: tau_s = 29.5 mN*m, omega_nl = 77 rad/s; section II.C:
# "a 30:1 reduction gear-motor (Pololu) ... at a voltage of 3.7 V"; section III.A: "Pololu
# 30:1 reduction high power micro metal gearmotor". Peak power tau_s*omega_nl/4 = 0.57 W
# (Table III).
#
# NOTE: these 3.7 V figures are the paper's own. They are NOT a linear scaling of
# Pololu's 6 V figures for the same part (see pololu-micro-metal-hp-6v.yaml: scaling
# the derived 6 V 30:1 entry to 3.7 V gives about 27 mN*m and 73 rad/s, and Pololu's
# own figures changed between datasheet revisions). Use this profile to reproduce the
# paper; use the catalog line for design studies.
#
# From Pololu's "Micro Metal Gearmotors" datasheet (Rev 2.0, May 2018): exact gear ratio
# 29.86:1 (the gearbox is shared by every motor type of the line), rated voltage 6 V,
# approximate weight 10 g (9.5 g in older product pages). The stall current at 3.7 V is
# not given by the paper or Pololu, so it is left unknown.
#
# ELECTRICAL MODEL (controllers, batteries; issue 12): it needs a stall current, and takes
# `assumed_stall_current` while `stall_current` is unknown: the HP 6V line's 1.5 A at 6 V
# (pololu-micro-metal-hp-6v.yaml, itself derived there from the HPCB 12V figures; the motor,
# not the gearbox, sets the stall current) scaled to 3.7 V like any ideal DC motor's:
# 1.5 A x 3.7 / 6 = 0.925 A. With the figures above this gives R = 4.0 ohm, k = 31.9 mN*m/A and
# (tailright.physics.motor) a drivetrain friction that implies a no-load current of 0.31 A: an
# apparent efficiency tau_s omega_nl / (V i_s) of 0.66 (the HP 6V 29.86:1 entry's own figures give
# 0.58). This key is read by the electrical model only, and left out of sweep point ids otherwise.
name: pololu-hp-30
line: pololu-micro-metal-hp-6v
description: Pololu 30:1 HP micro metal gearmotor at 3.7 V, as in the paper
source: Casarez & Fearing, Table I (tau_s, omega_nl at 3.7 V); Pololu Micro Metal Gearmotors datasheet (ratio, rating, mass)
voltage: 3.7 V
rated_voltage: 6 V
gear_ratio: 29.86
gearbox_efficiency: null
stall_torque: 29.5 mN*m
no_load_speed: 77 rad/s
stall_current: null
assumed_stall_current: 0.925 A
mass: 10 g
published: [stall_torque, no_load_speed, voltage, rated_voltage, gear_ratio, mass]
