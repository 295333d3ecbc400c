# Flat carbon-fibre beam tail of the paper's robot (3 mm wide, 10 cm long; 9 cm effective
# length in the roll plane because the motor is angled upward, section III.A).
# Casarez & Fearing, Table I.
name: carbon-9cm
source: Casarez & Fearing, Table I
description: flat carbon-fibre beam with shaft attachment, 9 cm effective roll-plane length
mass: 0.8 g            # m_t
inertia: 135 g*cm^2    # J_t, about the tail C.o.M.
length: 9 cm           # l_t, pivot to tip in the roll plane
com_distance: 1.5 cm   # l_G,t, pivot to tail C.o.M.
# The pivot, as a body-frame offset from the body C.o.M. (along the width, along the height):
# the paper pivots the tail at the body C.o.M. (Fig. 2a), so both are 0 (also the default).
pivot_x: 0 cm
pivot_y: 0 cm
