# Generalisation (§I, §VIII-A): the library pour-in, unchanged, on Baxter (bimanual,
# from example-robot-data), a robot it was not written for: bottle in the right
# gripper H1, mug in the left H2 (examples/scenes/baxter_pour.yaml). Goal: >= 90 %.
name: G-baxter-pour-in
title: pour-in carried over to baxter
kind: generalisation
strategy: {file: pour_in.sg, name: PourIn}
robot: baxter
scene: baxter_pour.yaml
timeout: 30
runs: 20
planners: [tdcsp-rrt, rrt]
goal: {success: 90}
