# Table II row B with the learned strategy: the powerful pouring as `stratgraph learn`
# learns it from four demonstrations of the scripted demonstrator
# (examples/experiments/learned_powerful_pouring.sg says how), on the same robot and scene as row B.
name: B-learned
title: powerful pouring, learned from 4 demonstrations
kind: table
strategy: {file: learned_powerful_pouring.sg, name: PowerfulPouring}
robot: kuka-schunk
scene: kitchen_pour.yaml
timeout: 30   # s per run, as row B
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz) row B (the paper planned a hand-extended learned strategy)
  tdcsp-rrt: {median: 6.2, success: 98}
  rrt: {median: null, success: null}
