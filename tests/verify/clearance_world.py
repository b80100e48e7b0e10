"""A kitchen where a straight joint move of the mug passes 30 mm above a ball (m, rad), and a
strategy that asks the mug to keep 50 mm from every obstacle on its way to where that move
ends (a goal placed at start(cup)): shared by the verify and planning tests of Clearance."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from stratgraph_cli import resources

#: the joint the straight move turns, and by how much (rad)
JOINT, TURN = "H2_a4", 0.6
#: the ball's radius and its gap to the mug's bottom at the middle of the straight move (m)
BALL, GAP = 0.03, 0.03
CLEARANCE = 0.05

STRATEGY = """use Mug from "objects"

strategy KeepClear(cup: Mug) {{
    start s
    target t {{
        cup.r in Sphere(r0 = 0 mm, r1 = 15 mm) at start(cup) * Pose(xyz = [{x:.1f} mm, {y:.1f} mm, {z:.1f} mm])
    }}
    s -> t [1 s, 6 s] {{
        cup in Clearance(d = {d:g} mm)
        cup.q in Cone(a0 = 0 deg, a1 = 25 deg, h = 1) at world
    }}
}}
"""


def write_world(tmp: Path, robot) -> tuple[Path, Path, np.ndarray, np.ndarray]:
    """(scene file, strategy file, q0, q1): the straight move q0 → q1 of the mug (held by H2)
    passes the ball at GAP; the strategy's goal is where q1 puts the mug."""
    from stratgraph_cli.world.scene import load_scene

    source = resources.scenes_dir() / "kitchen_pour.yaml"
    kitchen = load_scene(source, robot)
    q0 = np.asarray(kitchen.start, dtype=float)
    q1 = q0.copy()
    q1[robot.joint_names.index(JOINT)] += TURN
    p0, p1, pm = (kitchen.frame_pose("mug", None, q) for q in (q0, q1, 0.5 * (q0 + q1)))
    ball = pm[:3, :3] @ np.array([0.0, 0.0, -GAP - BALL]) + pm[:3, 3]  # below its bottom
    move = p1[:3, 3] - p0[:3, 3]
    raw = yaml.safe_load(source.read_text())
    raw["obstacles"].append({"name": "ball", "shape": "sphere", "size": [BALL],
                             "pose": {"xyz": [float(v) for v in ball]}})
    scene = tmp / "kitchen_ball.yaml"
    scene.write_text(yaml.safe_dump(raw, sort_keys=False))
    goal = p0[:3, :3].T @ move * 1000.0  # mm, in the mug's frame at the start
    strategy = tmp / "keep_clear.sg"
    strategy.write_text(STRATEGY.format(x=goal[0], y=goal[1], z=goal[2], d=CLEARANCE * 1000))
    return scene, strategy, q0, q1
