# Panda at the edge of a table: a bottle in the gripper (H1), a glass on the table.
# The robot base is at the world origin, level with the table top (z = 0).
robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}
  glass: {type: Glass, pose: {xyz: [0.5, -0.2, 0.0]}}
  bottle: {type: Bottle, held_by: H1, grasp: grasp}
obstacles:
  - {name: wall, shape: box, size: [1.4, 0.02, 0.8], pose: {xyz: [0.5, -0.65, 0.4]}}
start: {panda_joint1: 0.1126, panda_joint2: -0.6474, panda_joint3: 0.4403, panda_joint4: -2.9218, panda_joint5: -2.4421, panda_joint6: 2.3902, panda_joint7: 0.5244, panda_finger_joint1: 0.03}   # bottle upright
bind: {bottle: bottle, cup: glass}
