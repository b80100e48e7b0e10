# §VIII-A pour-in on the kuka-schunk: a kitchen table with obstacles that differ from
# the demonstration's (a kettle, a fruit bowl, a wall cupboard above), the bottle held
# by the right hand H1 and a mug (not the demonstration's cup) held by the left hand H2.
# The robot's torso stands on the floor at the world origin; the table top is at 0.75 m.
# Grasps: the objects stand upright between thumb and fingers, 4.5 cm in front of the palm.
robot: kuka-schunk
objects:
  table: {type: Table, pose: {xyz: [0.85, 0.0, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}}
  bottle: {type: Bottle, held_by: H1, grasp: {xyz: [0.0, -0.10, 0.0], rpy: [-1.5707963267948966, 0.0, 0.0]}}
  mug: {type: Mug, held_by: H2, grasp: {xyz: [0.0, 0.05, 0.0], rpy: [1.5707963267948966, 0.0, 0.0]}}
  tray: {type: Tray, pose: {xyz: [0.95, 0.25, 0.75]}}
obstacles:
  - {name: kettle, shape: cylinder, size: [0.08, 0.24], pose: {xyz: [1.05, -0.25, 0.87]}}
  - {name: bowl, shape: sphere, size: [0.09], pose: {xyz: [1.1, 0.05, 0.8]}}
  - {name: cupboard, shape: box, size: [0.35, 1.2, 0.5], pose: {xyz: [1.1, 0.0, 1.75]}}
start:   # both objects upright above the table, hands closed around them
  {H1_a1: 0.8364, H1_a2: -0.1059, H1_a3: -0.7239, H1_a4: 2.0775, H1_a5: 0.1995, H1_a6: 0.5949, H1_a7: -0.6198,
   H2_a1: -0.7362, H2_a2: -0.0207, H2_a3: 0.7896, H2_a4: 2.0285, H2_a5: 0.1235, H2_a6: 0.4835, H2_a7: 0.3990,
   G1_thumb_rot: 0.9, G1_thumb_prox: 0.2, G1_thumb_mid: 0.2, G1_index_prox: 0.8, G1_index_mid: 0.8, G1_middle_prox: 0.8, G1_middle_mid: 0.8, G1_ring_prox: 0.8, G1_ring_mid: 0.8,
   G2_thumb_rot: 0.9, G2_thumb_prox: 0.2, G2_thumb_mid: 0.2, G2_index_prox: 0.8, G2_index_mid: 0.8, G2_middle_prox: 0.8, G2_middle_mid: 0.8, G2_ring_prox: 0.8, G2_ring_mid: 0.8}
bind: {bottle: bottle, cup: mug}
