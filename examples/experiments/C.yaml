# Table II row C (§VIII-C): the force grasp of Fig. 2 on the second robot system (UR5 arm, wrist force sensor, Barrett hand), linearised.
name: C
title: force grasp
kind: table
strategy: {file: force_grasp.sg, name: ForceGrasp}
robot: ur5-barrett
scene: force_grasp.yaml
timeout: 30   # s per run (the paper's runs were unbounded; its D baselines were stopped at 20 s)
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz): median planning time (s) and success rate (%)
  tdcsp-rrt: {median: 2.7, success: 100}
  rrt: {median: null, success: null}
