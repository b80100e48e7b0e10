# Table II row D3 (§VIII-D, Fig. 10): on a table to a target parallel to the axes, bypassing an area; planned whole.
name: D3
title: parallel to the axes round an area
kind: table
strategy: {file: d3_parallel.sg, name: D3}
robot: kuka-schunk
scene: d3_table.yaml
timeout: 20   # s per run (the paper's runs were unbounded; its D baselines were stopped at 20 s)
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz): median planning time (s) and success rate (%)
  tdcsp-rrt: {median: 2.2, success: 100}
  rrt: {median: ">= 20", success: 0}
