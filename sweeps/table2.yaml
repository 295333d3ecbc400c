# Table II of Casarez & Fearing, the simulation column: terrestrial righting time on the
# seven surfaces. The starred cases (carpets and rocks) were simulated with an initial
# horizontal body velocity of 12.5 cm/s; a zip moves the surface and that option together,
# so the whole column is one spec and one table (the initial_slip_cm_s column says which).
description: Table II simulation column, terrestrial righting time on the paper's surfaces
model: terrestrial
robot: velociroach
axes:
  zip:
    surface: [wood, polystyrene, tile, low-pile-carpet, high-pile-carpet, fixed-rocks, loose-rocks]
    options.initial_slip: [0 cm/s, 0 cm/s, 0 cm/s, 12.5 cm/s, 12.5 cm/s, 12.5 cm/s, 12.5 cm/s]
