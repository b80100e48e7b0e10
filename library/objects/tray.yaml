# A serving tray 45 cm × 32 cm with 3 cm rims. Origin: centre of the bottom face, +z up.
name: Tray
geometry:
  - shape: box                 # floor
    size: [0.45, 0.32, 0.008]
    pose: {xyz: [0.0, 0.0, 0.004]}
  - shape: box                 # rims
    size: [0.45, 0.008, 0.03]
    pose: {xyz: [0.0, 0.156, 0.015]}
  - shape: box
    size: [0.45, 0.008, 0.03]
    pose: {xyz: [0.0, -0.156, 0.015]}
  - shape: box
    size: [0.008, 0.32, 0.03]
    pose: {xyz: [0.221, 0.0, 0.015]}
  - shape: box
    size: [0.008, 0.32, 0.03]
    pose: {xyz: [-0.221, 0.0, 0.015]}
frames:
  bottom: {}
  surface: {xyz: [0.0, 0.0, 0.008]}          # upper face of the floor
  grasp_left: {xyz: [-0.221, 0.0, 0.03], rpy: [0.0, 1.5707963267948966, 0.0]}
  grasp_right: {xyz: [0.221, 0.0, 0.03], rpy: [0.0, -1.5707963267948966, 0.0]}
regions:
  # Inside the rims, from 1 cm below the surface to 11 cm above it.
  surface: {type: Cube, frame: surface, offset: {xyz: [0.0, 0.0, 0.05]}, r: [0.205, 0.14, 0.06]}
properties:
  mass: 0.6
