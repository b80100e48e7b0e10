# §VIII-C carried over to the Panda (generalisation row of Table II): the force grasp
# of force_grasp.sg, written for the ur5-barrett, with a small box lying on a table in
# front of the Panda. The Panda's base is the world origin, level with the table top
# (z = 0), so the strategy's world-frame lift target is the one of the UR5 scene. The
# gripper G1 may touch the box. The Panda has no wrist force sensor: the strategy's
# force condition is not planned (it is checked on recorded runs) either way.
robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}
  box: {type: Box, pose: {xyz: [0.45, 0.1, 0.0], rpy: [0.0, 0.0, 0.3]}, allow_contact: [G1]}
start: open
bind: {object: box}
