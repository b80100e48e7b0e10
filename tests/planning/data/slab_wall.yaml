# The hand of the Panda crosses over a wall while held on a 2 mm-thick horizontal slab
# (tests/planning/data/slab_wall.sg): the wall's top is 13 mm below the slab's centre,
# so fingers graze it between samples when the path is checked coarsely.
robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}
obstacles:
  - {name: wall, shape: box, size: [0.30, 0.04, 0.39], pose: {xyz: [0.60, 0.0, 0.195]}}
start:
  {panda_joint1: -0.6, panda_joint2: -0.3, panda_joint3: 0.0, panda_joint4: -2.2, panda_joint5: 0.0,
   panda_joint6: 1.9, panda_joint7: 0.785398, panda_finger_joint1: 0.04}
