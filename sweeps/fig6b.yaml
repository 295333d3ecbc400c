# Fig. 6b of Casarez & Fearing: terrestrial righting time vs tail length, one line per
# uniform friction mu = mu_body = mu_tail (the zip moves both together).
description: Fig. 6b, terrestrial righting time vs tail length and uniform friction
model: terrestrial
robot: velociroach
surface: wood
axes:
  tail.length: {from: 5 cm, to: 15 cm, num: 6}
  zip:
    surface.mu_body: [0.1, 0.3, 0.5, 0.7, 0.9]
    surface.mu_tail: [0.1, 0.3, 0.5, 0.7, 0.9]
