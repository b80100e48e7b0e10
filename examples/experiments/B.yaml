# Table II row B (§VIII-B): powerful pouring (the pour-in with its tilt replaced by the pouring strategy of Fig. 9), linearised, on the kuka-schunk.
name: B
title: powerful pouring
kind: table
strategy: {file: powerful_pouring.sg, name: PowerfulPouring}
robot: kuka-schunk
scene: kitchen_pour.yaml
timeout: 30   # s per run (the paper's runs were unbounded; its D baselines were stopped at 20 s)
runs: 100   # TDCSP-RRT runs per row (the plain RRT baseline runs at most 10: bench/jobs.py)
planners: [tdcsp-rrt, rrt]
paper:   # Table II (Core 2 Duo, 2.4 GHz): median planning time (s) and success rate (%)
  tdcsp-rrt: {median: 6.2, success: 98}
  rrt: {median: null, success: null}
