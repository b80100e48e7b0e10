# §VIII-D1 on the kuka-schunk: two grasped objects moved at the same time (a box in the
# right hand H1, a glass in the left hand H2) above a table with a bowl between them.
robot: kuka-schunk
objects:
  table: {type: Table, pose: {xyz: [0.85, 0.0, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}}
  box: {type: Box, held_by: H1, grasp: {xyz: [0.0, -0.04, 0.0], rpy: [-1.5707963267948966, 0.0, 0.0]}}
  glass: {type: Glass, held_by: H2, grasp: {xyz: [0.0, 0.06, 0.0], rpy: [1.5707963267948966, 0.0, 0.0]}}
obstacles:
  - {name: bowl, shape: sphere, size: [0.09], pose: {xyz: [1.1, 0.0, 0.8]}}
start:   # held objects upright, hands closed around them (thumb opposed)
  {H1_a1: 0.7692, H1_a2: -0.0465, H1_a3: -0.7589, H1_a4: 2.0522, H1_a5: 0.0139, H1_a6: 0.5222, H1_a7: -0.5037,
   H2_a1: -0.7692, H2_a2: -0.0465, H2_a3: 0.7589, H2_a4: 2.0522, H2_a5: -0.0139, H2_a6: 0.5222, H2_a7: 0.5037,
   G1_thumb_rot: 0.9, G1_thumb_prox: 0.2, G1_thumb_mid: 0.2, G1_index_prox: 0.8, G1_index_mid: 0.8, G1_middle_prox: 0.8, G1_middle_mid: 0.8, G1_ring_prox: 0.8, G1_ring_mid: 0.8,
   G2_thumb_rot: 0.9, G2_thumb_prox: 0.2, G2_thumb_mid: 0.2, G2_index_prox: 0.8, G2_index_mid: 0.8, G2_middle_prox: 0.8, G2_middle_mid: 0.8, G2_ring_prox: 0.8, G2_ring_mid: 0.8}
bind: {first: box, second: glass}
