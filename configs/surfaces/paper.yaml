# The seven test surfaces of Casarez & Fearing, Table II (and Fig. 9).
#
# How the paper measured them (section III.B): inclined-plane tests of *static* friction.
#   mu_body: the robot's polycarbonate shell on the surface;
#   mu_tail: the robot's polyurethane C-legs on the surface, which approximates the
#            higher effective friction of the tail engaging rough surfaces (carpet, rocks).
# The model uses equal static and kinetic coefficients.
#
# Simulation notes from Table II: the paper's simulated righting times are wood 235 ms,
# polystyrene 217, tile 226, and (marked *) low-pile carpet 214, high-pile carpet 229,
# fixed and loose rocks 231; the starred cases used an initial horizontal body velocity
# of 12.5 cm/s because from rest the tail stuck with non-physical contact forces.
source: Casarez & Fearing, Table II
measurement: inclined-plane static friction, mu_body with the polycarbonate shell, mu_tail with the polyurethane C-leg
# Every test of the paper is on level ground: slope 0 (also the default). A surface's slope
# (alpha > 0: the ground rises on the side the robot tips over, it rights uphill) goes in its
# own entry or here, e.g. `slope: 10 deg`.
defaults:
  slope: 0 deg
surfaces:
  wood:
    mu_body: 0.4
    mu_tail: 0.5
    description: flat wood board
  polystyrene:
    mu_body: 0.3
    mu_tail: 0.3
    description: polystyrene foam sheet
  tile:
    mu_body: 0.35
    mu_tail: 0.45
    description: floor tile
  low-pile-carpet:
    mu_body: 0.25
    mu_tail: 1
    description: low-pile carpet (paper simulated with 12.5 cm/s initial slip)
  high-pile-carpet:
    mu_body: 0.35
    mu_tail: 1
    description: high-pile carpet (paper simulated with 12.5 cm/s initial slip)
  # Rough ground (issue 13): the paper gives no profile, only "centimeter-scale rocks either fixed
  # in a single layer or loosely packed in multiple layers" (section IV). The roughness (RMS height)
  # and roughness_length (correlation length) below are ASSUMED from that sentence, not measured:
  # a single layer of ~2 cm rocks, sigma ~ 0.4 cm over ~1 cm; several loose layers, higher and
  # longer bumps, 0.6 cm over 1.5 cm. `assumed:` lists them, as a motor's `published:` lists its
  # datasheet figures. Only the physical maneuver (--flight physical) meets the profile; the paper's
  # flight rule and the ballistic flight keep the flat mean plane the paper simulated, so Table II's
  # simulation column and its sweep table (sweeps/table2.yaml) are unchanged.
  fixed-rocks:
    mu_body: 0.35
    mu_tail: 1.2
    roughness: 0.4 cm
    roughness_length: 1 cm
    assumed: [roughness, roughness_length]
    description: rocks fixed in place (paper simulated with 12.5 cm/s initial slip)
  loose-rocks:
    mu_body: 0.35
    mu_tail: 1.2
    roughness: 0.6 cm
    roughness_length: 1.5 cm
    assumed: [roughness, roughness_length]
    description: loose rocks (paper simulated with 12.5 cm/s initial slip)
