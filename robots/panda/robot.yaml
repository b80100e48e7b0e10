# Franka Emika Panda from example-robot-data (primitive collision shapes), 7-DOF arm
# H1 with a parallel gripper G1 (the second finger mimics the first).
name: panda
urdf: {package: example-robot-data, path: robots/panda_description/urdf/panda_collision.urdf}
srdf: {package: example-robot-data, path: robots/panda_description/srdf/panda.srdf}
manipulators:
  H1:
    tip: panda_hand_tcp
    joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  G1:
    joints: [panda_finger_joint1]
    fingertips: [panda_leftfinger, panda_rightfinger]
configurations:
  home: {panda_joint2: -0.785398, panda_joint4: -2.35619, panda_joint6: 1.5707, panda_joint7: 0.785398, panda_finger_joint1: 0.001}
  open: {panda_joint2: -0.785398, panda_joint4: -2.35619, panda_joint6: 1.5707, panda_joint7: 0.785398, panda_finger_joint1: 0.04}
default_scene: panda_pour.yaml
