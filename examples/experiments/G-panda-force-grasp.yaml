# Generalisation (§I, §VIII-C): the library force grasp, unchanged, on the Panda. The
# strategy says "fingers open" and "fingers closed onto the object" by the hand's
# fingertips (G1.fingertips.r: every fingertip frame robot.yaml lists for G1), not by
# joint indices, so it carries over from the Barrett hand's three fingers and four
# joints to the Panda gripper's two fingers and one joint. Goal of the issue: >= 90 %.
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
