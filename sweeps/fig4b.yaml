# Fig. 4b of Casarez & Fearing: quasi-static tail torque required vs shell minor radius r_h,
# one line per shell offset h_c, at l_t = 9 cm and mu = mu_body = mu_tail = 0.5.
# r_h runs up to r_w = 5.5 cm (a circular shell); the paper does not print the exact
# ranges, these span its plot.
description: Fig. 4b, quasi-static required torque vs shell minor radius and offset
model: quasi-static
robot: velociroach
surface: wood
set:
  tail.length: 9 cm
  surface.mu_body: 0.5
  surface.mu_tail: 0.5
axes:
  shell.offset: [0 cm, 0.5 cm, 1 cm, 1.5 cm, 2 cm]
  shell.minor_radius: {from: 2.5 cm, to: 5.5 cm, num: 7}
