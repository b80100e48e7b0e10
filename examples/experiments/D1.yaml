# Table II row D1 (§VIII-D, Fig. 10): two grasped objects moved at the same time by both arms; planned whole (no subgoals).
name: D1
title: two objects in parallel
kind: table
strategy: {file: d1_two_objects.sg, name: D1}
robot: kuka-schunk
scene: d1_two_objects.yaml
timeout: 20   # s per run (the paper's runs were unbounded; its D baselines were stopped at 20 s)
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz): median planning time (s) and success rate (%)
  tdcsp-rrt: {median: 3.7, success: 95}
  rrt: {median: 5.8, success: 81}
