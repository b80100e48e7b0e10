# Panda constrained-planning suite (MoveIt tutorial style), orientation constraint: the hand pointing down, past a
# post (examples/scenes/panda_constrained.yaml). A single-arc problem: run by TDCSP-RRT
# and, with --peer ompl, by OMPL's ProjectedStateSpace + RRTConnect on the same
# kinematics and collision checker. Goal: success >= OMPL's, median time ratio <= 1.
name: panda-orientation
title: panda, the hand pointing down
kind: peer
strategy: {file: panda_constrained.sg, name: PandaOrientation}
robot: panda
scene: panda_constrained.yaml
timeout: 10
runs: 20
planners: [tdcsp-rrt]
