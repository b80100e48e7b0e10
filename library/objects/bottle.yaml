# A 0.75 l bottle: 7 cm diameter, 25 cm high, a 2.8 cm neck.
# Origin: centre of the bottom face, +z up (the bottle's axis).
name: Bottle
geometry:
  - shape: cylinder            # body
    size: [0.035, 0.18]
    pose: {xyz: [0.0, 0.0, 0.09]}
  - shape: cylinder            # shoulder and neck
    size: [0.014, 0.07]
    pose: {xyz: [0.0, 0.0, 0.215]}
frames:
  bottom: {}
  opening: {xyz: [0.0, 0.0, 0.25]}          # centre of the mouth
  neck: {xyz: [0.0, 0.0, 0.21]}
  grasp: {xyz: [0.0, 0.0, 0.10], rpy: [0.0, 1.5707963267948966, 0.0]}  # z = approach along +x
regions:
  opening: {type: Cylinder, frame: opening, r0: 0.0, r1: 0.012, h: 0.05}
axis: [0.0, 0.0, 1.0]
properties:
  mass: 1.2
  capacity: 0.00075
