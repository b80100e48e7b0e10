# A drinking glass: 7 cm diameter, 12 cm high. Origin: centre of the bottom face, +z up.
name: Glass
geometry:
  - shape: cylinder
    size: [0.035, 0.12]
    pose: {xyz: [0.0, 0.0, 0.06]}
frames:
  bottom: {}
  opening: {xyz: [0.0, 0.0, 0.12]}
  grasp: {xyz: [0.0, 0.0, 0.06], rpy: [0.0, 1.5707963267948966, 0.0]}
regions:
  opening: {type: Cylinder, frame: opening, r0: 0.0, r1: 0.03, h: 0.15}
axis: [0.0, 0.0, 1.0]
properties:
  mass: 0.2
  capacity: 0.00035
