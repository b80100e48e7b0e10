# The Panda constrained-planning suite (in the style of MoveIt's constrained-planning
# tutorial), run by TDCSP-RRT and by the OMPL peer: the hand moves from the right of a
# post to its left, pointing down, 0.40 m above the table top. The post blocks the
# direct way, so every constraint (box, plane, line, orientation) has to be met around
# it. The robot base is the world origin, level with the table top (z = 0).
robot: panda
objects:
  table: {type: Table, pose: {xyz: [0.65, 0.0, -0.75], rpy: [0.0, 0.0, 1.5707963267948966]}}
obstacles:
  - {name: post, shape: box, size: [0.12, 0.08, 0.5], pose: {xyz: [0.52, 0.0, 0.25]}}
start:   # hand at (0.383, -0.262, 0.403), pointing down, gripper open
  {panda_joint1: -0.6, panda_joint2: -0.3, panda_joint3: 0.0, panda_joint4: -2.2, panda_joint5: 0.0,
   panda_joint6: 1.9, panda_joint7: 0.785398, panda_finger_joint1: 0.04}
