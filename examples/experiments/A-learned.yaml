# Table II row A with the learned strategy (§VIII-A: "the learned strategy graph"): the
# pour-in as `stratgraph learn` learns it from the bundled demonstrations
# (examples/experiments/learned_pour_in.sg says how), on the same robot and scene as row A.
name: A-learned
title: pour-in, learned from 4 demonstrations
kind: table
strategy: {file: learned_pour_in.sg, name: PourIn}
robot: kuka-schunk
scene: kitchen_pour.yaml
timeout: 30   # s per run, as row A
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz) row A, which the paper planned from its learned strategy
  tdcsp-rrt: {median: 5.3, success: 90}
  rrt: {median: null, success: null}
