# A wider, lower mug: 9 cm diameter, 9.5 cm high — "a different cup" for scenes.
# Origin: centre of the bottom face, +z up.
name: Mug
geometry:
  - shape: cylinder
    size: [0.045, 0.095]
    pose: {xyz: [0.0, 0.0, 0.0475]}
  - shape: box
    size: [0.035, 0.014, 0.065]
    pose: {xyz: [0.06, 0.0, 0.05]}
frames:
  bottom: {}
  opening: {xyz: [0.0, 0.0, 0.095]}
  grasp: {xyz: [0.0, 0.0, 0.05], rpy: [0.0, 1.5707963267948966, 0.0]}
  handle: {xyz: [0.06, 0.0, 0.05]}
regions:
  opening: {type: Cylinder, frame: opening, r0: 0.0, r1: 0.04, h: 0.15}
axis: [0.0, 0.0, 1.0]
properties:
  mass: 0.35
  capacity: 0.00035
