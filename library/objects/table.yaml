# A table 1.2 m × 0.8 m with its top surface at 0.75 m.
# Origin: on the floor, below the centre of the top, +z up; frame `top` is the top surface.
name: Table
geometry:
  - shape: box                 # top plate, 4 cm thick
    size: [1.2, 0.8, 0.04]
    pose: {xyz: [0.0, 0.0, 0.73]}
  - shape: box
    size: [0.05, 0.05, 0.71]
    pose: {xyz: [0.55, 0.35, 0.355]}
  - shape: box
    size: [0.05, 0.05, 0.71]
    pose: {xyz: [-0.55, 0.35, 0.355]}
  - shape: box
    size: [0.05, 0.05, 0.71]
    pose: {xyz: [0.55, -0.35, 0.355]}
  - shape: box
    size: [0.05, 0.05, 0.71]
    pose: {xyz: [-0.55, -0.35, 0.355]}
frames:
  floor: {}
  top: {xyz: [0.0, 0.0, 0.75]}
regions:
  # A box of space resting on the top: from 1 cm below the surface to 21 cm above it,
  # 2 cm in from the edges (a Cube's r are half-extents about its centre).
  top: {type: Cube, frame: top, offset: {xyz: [0.0, 0.0, 0.1]}, r: [0.58, 0.38, 0.11]}
properties:
  mass: 25.0
