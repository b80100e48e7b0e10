# §VIII-D2 on the kuka-schunk: motions on a table. A box held by the right hand H1
# just above the table top moves to a target while bypassing a point; the left arm
# rests in its home configuration. The table is cluttered (the paper's text does not
# size its scene; ours): a book stack in the inner corner of the L that the two
# corridors of d2_bypass.sg make, a vase past the bypassed point, a mug beyond the
# target and a cup beside the second corridor. The upright box (6 x 6 x 8 cm) passes
# every one 2-4 cm off; a box turned freely (D2.3), or the hand round it, does not.
robot: kuka-schunk
objects:
  table: {type: Table, pose: {xyz: [0.85, 0.0, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}}
  box: {type: Box, held_by: H1, grasp: {xyz: [0.0, -0.04, 0.0], rpy: [-1.5707963267948966, 0.0, 0.0]}}
obstacles:   # on the table top (z = 0.75 m); the corridors: x 0.55-0.85, y -0.30 to -0.20 and x 0.75-0.85, y -0.30 to 0.0
  - {name: books, shape: box, size: [0.14, 0.12, 0.10], pose: {xyz: [0.63, -0.07, 0.80]}}
  - {name: vase, shape: cylinder, size: [0.035, 0.25], pose: {xyz: [0.94, -0.34, 0.875]}}
  - {name: mug, shape: cylinder, size: [0.04, 0.10], pose: {xyz: [0.80, 0.09, 0.80]}}
  - {name: cup, shape: cylinder, size: [0.04, 0.12], pose: {xyz: [0.95, -0.12, 0.81]}}
start:   # the box upright 4 cm above the table top; G1 closed around it, H2 and G2 at home
  {H1_a1: 0.8874, H1_a2: 0.3109, H1_a3: -0.9643, H1_a4: 2.0683, H1_a5: -0.1882, H1_a6: 0.3140, H1_a7: -0.5985,
   G1_thumb_rot: 0.9, G1_thumb_prox: 0.2, G1_thumb_mid: 0.2, G1_index_prox: 0.8, G1_index_mid: 0.8, G1_middle_prox: 0.8, G1_middle_mid: 0.8, G1_ring_prox: 0.8, G1_ring_mid: 0.8,
   H2_a1: -0.9, H2_a2: -0.3, H2_a3: 0.7, H2_a4: 1.9, H2_a5: -0.75, H2_a6: 0.8, H2_a7: 0.7,
   G2_thumb_prox: 0.2, G2_thumb_mid: 0.2, G2_index_prox: 0.2, G2_index_mid: 0.2, G2_middle_prox: 0.2, G2_middle_mid: 0.2, G2_ring_prox: 0.2, G2_ring_mid: 0.2}
bind: {object: box}
