# §VIII-C on the ur5-barrett: a small box lying on a table is grasped, its exact
# position found with the wrist force/torque sensor F1. The UR5 stands on the table
# top (z = 0) at the world origin; the Barrett hand G1 may touch the box.
robot: ur5-barrett
objects:
  table: {type: Table, pose: {xyz: [0.3, 0.0, -0.75]}}
  box: {type: Box, pose: {xyz: [0.45, 0.1, 0.0], rpy: [0.0, 0.0, 0.3]}, allow_contact: [G1]}
obstacles:
  - {name: wall, shape: box, size: [0.02, 0.8, 0.6], pose: {xyz: [-0.28, 0.0, 0.3]}}
start: home
bind: {object: box}
