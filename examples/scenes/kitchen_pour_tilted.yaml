# kitchen_pour.yaml (§VIII-A) with the start state that a TDCSP-RRT plan of PourIn
# (pour_in.sg, seed 0) reached at node `tilted`: the bottle tilted, its opening above the mug opening.
# The start of a single-arc problem of examples/experiments/pour_in_arcs.sg.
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
start:
  {H1_a1: 1.731679091787, H1_a2: -1.459111101313, H1_a3: 1.619054388696, H1_a4: -2.079588654059, H1_a5: -2.96705972839,
   H1_a6: 0.513383805054, H1_a7: -0.445589223255, H2_a1: -1.019970483082, H2_a2: -1.513274944394, H2_a3: -1.936571404907,
   H2_a4: -1.654300730865, H2_a5: 1.232824291218, H2_a6: -0.011531199631, H2_a7: 1.069626364312, G1_index_abd: 0.0,
   G1_index_prox: 0.8, G1_index_mid: 0.8, G1_middle_abd: 0.0, G1_middle_prox: 0.8, G1_middle_mid: 0.8,
   G1_ring_abd: 0.0, G1_ring_prox: 0.8, G1_ring_mid: 0.8, G1_thumb_rot: 0.9, G1_thumb_abd: 0.0,
   G1_thumb_prox: 0.2, G1_thumb_mid: 0.2, G2_index_abd: 0.0, G2_index_prox: 0.8, G2_index_mid: 0.8,
   G2_middle_abd: 0.0, G2_middle_prox: 0.8, G2_middle_mid: 0.8, G2_ring_abd: 0.0, G2_ring_prox: 0.8,
   G2_ring_mid: 0.8, G2_thumb_rot: 0.9, G2_thumb_abd: 0.0, G2_thumb_prox: 0.2, G2_thumb_mid: 0.2}
bind: {bottle: bottle, cup: mug}
