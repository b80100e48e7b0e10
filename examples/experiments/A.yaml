# Table II row A (§VIII-A): the learned bimanual pour-in, linearised at its subgoals, on the kuka-schunk in a kitchen it was not demonstrated in.
name: A
title: pour-in
kind: table
strategy: {file: pour_in.sg, name: PourIn}
robot: kuka-schunk
scene: kitchen_pour.yaml
timeout: 30   # s per run (the paper's runs were unbounded; its D baselines were stopped at 20 s)
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz): median planning time (s) and success rate (%)
  tdcsp-rrt: {median: 5.3, success: 90}
  rrt: {median: null, success: null}
