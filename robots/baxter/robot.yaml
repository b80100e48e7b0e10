# Rethink Baxter from example-robot-data: two 7-DOF arms (H1 right, H2 left) with
# parallel grippers (G1 right, G2 left; the second finger of each mimics the first).
# The head pan joint is locked for planning.
name: baxter
urdf: {package: example-robot-data, path: robots/baxter_description/urdf/baxter.urdf}
srdf: {package: example-robot-data, path: robots/baxter_description/srdf/baxter_manipulation.srdf}
manipulators:
  H1:
    tip: right_gripper
    joints: [right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2]
  H2:
    tip: left_gripper
    joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
  G1:
    joints: [r_gripper_l_finger_joint]
    fingertips: [r_gripper_l_finger_tip, r_gripper_r_finger_tip]
  G2:
    joints: [l_gripper_l_finger_joint]
    fingertips: [l_gripper_l_finger_tip, l_gripper_r_finger_tip]
locked_joints: {head_pan: 0.0}
configurations:
  # the "untucked" pose of the Baxter SDK
  home:
    right_s0: 0.08
    right_s1: -1.0
    right_e0: 1.19
    right_e1: 1.94
    right_w0: -0.67
    right_w1: 1.03
    right_w2: 0.5
    left_s0: -0.08
    left_s1: -1.0
    left_e0: -1.19
    left_e1: 1.94
    left_w0: 0.67
    left_w1: 1.03
    left_w2: -0.5
    r_gripper_l_finger_joint: 0.02
    l_gripper_l_finger_joint: 0.02
default_scene: baxter_pour.yaml
