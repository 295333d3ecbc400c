# Fig. 6a of Casarez & Fearing: aerial righting time (inertial tail, Johnson et al. 2012)
# vs tail length, one line per tail end mass 2.6% .. 10.3% of the robot's mass (77.5 g:
# 2, 4, 6 and 8 g). aerial.end_mass_fraction is a sweep-only path of the aerial model.
description: Fig. 6a, aerial righting time vs tail length and end mass
model: aerial
robot: velociroach
axes:
  aerial.end_mass_fraction: [0.026, 0.0516, 0.0774, 0.103]
  tail.length: {from: 5 cm, to: 15 cm, num: 11}
