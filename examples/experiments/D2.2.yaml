# Table II row D2.2 (§VIII-D, Fig. 10): on a table to a target bypassing a point, rotation about z free; planned whole.
name: D2.2
title: bypass a point, free about z
kind: table
strategy: {file: d2_bypass.sg, name: D2_2}
robot: kuka-schunk
scene: d2_table.yaml
timeout: 20   # s per run (the paper's runs were unbounded; its D baselines were stopped at 20 s)
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz): median planning time (s) and success rate (%)
  tdcsp-rrt: {median: 3.0, success: 98}
  rrt: {median: ">= 20", success: 0}
