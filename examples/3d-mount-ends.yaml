# The robot in 3D (docs/guide/3d.md): how the tail's mount along the body and rounded shell ends change the
# righting time, the pitch and the yaw, on MuJoCo (the 3d extra).
#   tailright sweep examples/3d-mount-ends.yaml --out 3d.parquet --jobs 2
# 5 x 3 = 15 maneuvers, about 0.3 s each on one core.
model: terrestrial-3d
robot: velociroach
surface: wood
set:
  shell.length: 10 cm
axes:
  tail.mount_x: [-9 cm, -5 cm, 0 cm, 5 cm, 9 cm]
  shell.end_radius: [0 cm, 2 cm, 4 cm]
