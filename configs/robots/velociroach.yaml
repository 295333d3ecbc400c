# The paper's robot: VelociRoACH with protective shell and carbon-fibre tail.
# Casarez & Fearing, "Dynamic Terrestrial Self-Righting with a Minimal Tail",
# Table I (model parameters) and section III.A (platform).
name: velociroach
description: VelociRoACH with half-ellipse polycarbonate shell and a 9 cm carbon-fibre roll tail
source: Casarez & Fearing, Table I
body:
  # m_b, Table I. (Section III.A gives 77.5 g for the whole robot: m_b + m_t.)
  mass: 76.7 g
  # J_b, roll inertia about the body C.o.M., Table I.
  inertia: 583 g*cm^2
  # (w, h), overall width and height without the shell, Table I.
  width: 7.5 cm
  height: 4.5 cm
  # Leg tips (the physical maneuver's landing contacts), optional keys:
  #   leg_span: 7.5 cm     distance between the two leg tips, at body points (-leg_span/2, leg_height)
  #                        and (+leg_span/2, leg_height); default: the overall width w above (Table I)
  #   leg_height: 2.25 cm  leg-tip height above the body C.o.M., on the side away from the shell;
  #                        default: half the overall height h above (Table I: 4.5 cm / 2)
  # Left at their defaults here, which are Table I's numbers.
shell: velociroach-shell     # configs/shells/velociroach-shell.yaml
tail: carbon-9cm             # configs/tails/carbon-9cm.yaml
motor: pololu-hp-30          # configs/motors/pololu-hp-30.yaml (Table I tau_s, omega_nl at 3.7 V)
