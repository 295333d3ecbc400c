# Fig. 4a of Casarez & Fearing: quasi-static tail torque required vs tail length, one line
# per uniform friction mu = mu_body = mu_tail in {0, 0.5, 1}; shell r_h = 3.5 cm, h_c = 0 (Table I).
description: Fig. 4a, quasi-static required torque vs tail length and uniform friction
model: quasi-static
robot: velociroach
surface: wood
axes:
  tail.length: {from: 5 cm, to: 15 cm, num: 11}
  zip:
    surface.mu_body: [0, 0.5, 1]
    surface.mu_tail: [0, 0.5, 1]
