# A small graspable box (a tea box): 6 cm × 6 cm × 8 cm. Origin: centre of the bottom face, +z up.
name: Box
geometry:
  - shape: box
    size: [0.06, 0.06, 0.08]
    pose: {xyz: [0.0, 0.0, 0.04]}
frames:
  bottom: {}
  centre: {xyz: [0.0, 0.0, 0.04]}
  top: {xyz: [0.0, 0.0, 0.08]}
  grasp: {xyz: [0.0, 0.0, 0.04], rpy: [0.0, 1.5707963267948966, 0.0]}   # z = approach along +x
regions:
  # Space just above the lid, e.g. for a fingertip touching it from above.
  top: {type: Cube, frame: top, offset: {xyz: [0.0, 0.0, 0.01]}, r: [0.03, 0.03, 0.015]}
properties:
  mass: 0.1
