# §VIII-D3 on the kuka-schunk: motions on a table. A box held by the right hand H1
# just above the table top moves to a target parallel to a coordinate axis, bypassing
# an area; the area is an obstacle (a stack of coasters 8 cm high, inside x 0.68-0.87 m,
# y -0.28 to -0.13 m), a book stack and a vase stand on the table; the left arm rests at home.
robot: kuka-schunk
objects:
  table: {type: Table, pose: {xyz: [0.85, 0.0, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}}
  box: {type: Box, held_by: H1, grasp: {xyz: [0.0, -0.04, 0.0], rpy: [-1.5707963267948966, 0.0, 0.0]}}
obstacles:
  - {name: area, shape: box, size: [0.08, 0.07, 0.08], pose: {xyz: [0.775, -0.225, 0.79]}}
  - {name: books, shape: box, size: [0.2, 0.15, 0.12], pose: {xyz: [0.95, -0.35, 0.81]}}
  - {name: vase, shape: cylinder, size: [0.05, 0.3], pose: {xyz: [1.1, 0.1, 0.9]}}
start:   # the box upright 4 cm above the table top; G1 closed around it, H2 and G2 at home
  {H1_a1: 0.8874, H1_a2: 0.3109, H1_a3: -0.9643, H1_a4: 2.0683, H1_a5: -0.1882, H1_a6: 0.3140, H1_a7: -0.5985,
   G1_thumb_rot: 0.9, G1_thumb_prox: 0.2, G1_thumb_mid: 0.2, G1_index_prox: 0.8, G1_index_mid: 0.8, G1_middle_prox: 0.8, G1_middle_mid: 0.8, G1_ring_prox: 0.8, G1_ring_mid: 0.8,
   H2_a1: -0.9, H2_a2: -0.3, H2_a3: 0.7, H2_a4: 1.9, H2_a5: -0.75, H2_a6: 0.8, H2_a7: 0.7,
   G2_thumb_prox: 0.2, G2_thumb_mid: 0.2, G2_index_prox: 0.2, G2_index_mid: 0.2, G2_middle_prox: 0.2, G2_middle_mid: 0.2, G2_ring_prox: 0.2, G2_ring_mid: 0.2}
bind: {object: box}
