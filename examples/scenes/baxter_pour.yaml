# Baxter pours from a bottle in its right gripper (H1) into a mug in its left (H2),
# above a table in front of it. The robot base is the world origin.
robot: baxter
objects:
  table: {type: Table, pose: {xyz: [0.8, 0.0, -0.93], rpy: [0.0, 0.0, 1.5707963267948966]}}
  bottle: {type: Bottle, held_by: H1, grasp: grasp}
  mug: {type: Mug, held_by: H2, grasp: grasp}
  tray: {type: Tray, pose: {xyz: [0.75, 0.0, -0.18]}}
start:   # both held objects upright, the bottle right of the mug above the tray
  {left_s0: -1.2149, left_s1: 0.0506, left_e0: -0.2391, left_e1: 0.9801, left_w0: 1.5654, left_w1: 1.8501, left_w2: -2.6213,
   l_gripper_l_finger_joint: 0.0200, right_s0: -0.3725, right_s1: 0.6266, right_e0: 0.7881, right_e1: 2.1900, right_w0: 2.1996,
   right_w1: 1.6619, right_w2: 1.6965, r_gripper_l_finger_joint: 0.0200}
bind: {bottle: bottle, cup: mug}
