# The panda with no obstacle; the hand at (0.45 m, -0.15 m, 0.55 m) pointing down.
robot: panda
start: {panda_joint1: -0.3108, panda_joint2: -0.2348, panda_joint3: -0.0092, panda_joint4: -1.7575, panda_joint5: -0.0022, panda_joint6: 1.5227, panda_joint7: 0.7655, panda_finger_joint1: 0.04}
