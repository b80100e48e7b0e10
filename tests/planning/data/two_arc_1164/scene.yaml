# generated problem two-arc-1164 on panda (the generator before c435e72)
robot: panda
start: {panda_joint1: -1.956233, panda_joint2: -1.339435, panda_joint3: 1.931256, panda_joint4: -2.250548, panda_joint5: 1.102579, panda_joint6: 3.635909, panda_joint7: -0.225489, panda_finger_joint1: 0.001000}
obstacles:
  - {name: box1, shape: box, size: [0.1291, 0.1178, 0.0665], pose: {xyz: [0.6159, 0.1273, 0.3011], rpy: [0.0, 0.0, 1.5315]}}
  - {name: wall3, shape: box, size: [0.0305, 0.1404, 0.2267], pose: {xyz: [0.7072, 0.1777, 0.3525], rpy: [0.0, 0.0, -2.4497]}}
  - {name: shelf5, shape: box, size: [0.2826, 0.3558, 0.0200], pose: {xyz: [0.6321, 0.3811, -0.0661], rpy: [0.0, 0.0, -2.4497]}}
