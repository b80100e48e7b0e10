# Generalisation (§I, §VIII-C): the library force grasp, unchanged, on the Panda. Its
# Grasp sub-strategy constrains G1.theta[1..3], the three proximal finger joints of the
# Barrett hand; the Panda's gripper G1 has one joint, so the strategy cannot carry
# over: every run must fail with that reason (not crash). Goal of the issue: >= 90 %.
name: G-panda-force-grasp
title: force grasp carried over to panda
kind: generalisation
strategy: {file: force_grasp.sg, name: ForceGrasp}
robot: panda
scene: panda_force_grasp.yaml
timeout: 30
runs: 20
planners: [tdcsp-rrt, rrt]
goal: {success: 90}
