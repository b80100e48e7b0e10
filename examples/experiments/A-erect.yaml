# Table II row A as a single-arc problem: the erection (motion 4) of the pour-in on the kuka-schunk,
# from the state a TDCSP-RRT plan reached at `tilted` (examples/scenes/kitchen_pour_tilted.yaml).
# Run by TDCSP-RRT and, with --peer ompl, by OMPL's ProjectedStateSpace + RRTConnect.
name: A-erect
title: pour-in, the erection (motion 4) alone
kind: peer
strategy: {file: pour_in_arcs.sg, name: PourInErect}
robot: kuka-schunk
scene: kitchen_pour_tilted.yaml
timeout: 10
runs: 20
planners: [tdcsp-rrt]
