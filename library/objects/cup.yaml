# A ceramic cup with a handle: 8 cm diameter, 10 cm high. SI units (m, rad, kg).
# Origin: centre of the bottom face, +z up (the cup's axis).
name: Cup
geometry:
  - shape: cylinder            # body; cylinder size is [radius, length] along local z
    size: [0.04, 0.10]
    pose: {xyz: [0.0, 0.0, 0.05]}
  - shape: box                 # handle, on +x; box size is the full extents
    size: [0.03, 0.012, 0.06]
    pose: {xyz: [0.052, 0.0, 0.055]}
frames:
  bottom: {}
  opening: {xyz: [0.0, 0.0, 0.10]}          # centre of the rim plane
  grasp: {xyz: [0.0, 0.0, 0.05], rpy: [0.0, 1.5707963267948966, 0.0]}  # z = approach along +x
  handle: {xyz: [0.052, 0.0, 0.055]}
regions:
  # §VIII-A: a cylinder with inner radius 0 centred on the opening, rising above it.
  opening: {type: Cylinder, frame: opening, r0: 0.0, r1: 0.035, h: 0.15}
axis: [0.0, 0.0, 1.0]
properties:
  mass: 0.25          # kg
  capacity: 0.0003    # m^3
