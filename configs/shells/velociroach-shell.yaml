# Half-ellipse protective shell of the paper's VelociRoACH (0.254 mm polycarbonate, section III.A).
# Casarez & Fearing, Table I: (r_w, r_h) = (5.5, 3.5) cm, h_c = 0 cm.
name: velociroach-shell
source: Casarez & Fearing, Table I
description: 0.254 mm thermoformed polycarbonate half-ellipse shell
major_radius: 5.5 cm   # r_w, along the body width
minor_radius: 3.5 cm   # r_h, along the body height
offset: 0 cm           # h_c, ellipse centre above the body C.o.M.
