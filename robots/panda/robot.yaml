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
    tip: panda_hand   # the palm: a box the gripper picks up is held relative to it
    joints: [panda_finger_joint1]
    fingertips: [panda_leftfinger_tip, panda_rightfinger_tip]
# The URDF's finger frames sit at the fingers' bases, 45 mm above their pads; the
# fingertip frames are the centres of the fingers' rounded ends (the distal collision
# spheres, 15 mm outside the pad surfaces), as the Barrett hand's G1_f*_tip frames are
# the centres of its fingers' ends.
frames:
  panda_leftfinger_tip: {parent: panda_leftfinger, xyz: [0.0, 0.015, 0.045]}
  panda_rightfinger_tip: {parent: panda_rightfinger, xyz: [0.0, -0.015, 0.045]}
configurations:
  home: {panda_joint2: -0.785398, panda_joint4: -2.35619, panda_joint6: 1.5707, panda_joint7: 0.785398, panda_finger_joint1: 0.001}
  open: {panda_joint2: -0.785398, panda_joint4: -2.35619, panda_joint6: 1.5707, panda_joint7: 0.785398, panda_finger_joint1: 0.04}
default_scene: panda_pour.yaml
