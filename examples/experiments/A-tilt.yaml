# Table II row A as a single-arc problem: the tilt (motion 3) of the pour-in on the kuka-schunk,
# from the state a TDCSP-RRT plan reached at `above` (examples/scenes/kitchen_pour_above.yaml).
# Run by TDCSP-RRT and, with --peer ompl, by OMPL's ProjectedStateSpace + RRTConnect.
name: A-tilt
title: pour-in, the tilt (motion 3) alone
kind: peer
strategy: {file: pour_in_arcs.sg, name: PourInTilt}
robot: kuka-schunk
scene: kitchen_pour_above.yaml
timeout: 10
runs: 20
planners: [tdcsp-rrt]
