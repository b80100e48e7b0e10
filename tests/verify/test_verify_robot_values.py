"""The judge's constraint values on the robot agree with the world's own kinematics
(Scene.frame_pose on the robot model) and the region definitions: a position in a moving
region frame (the bottle's opening in the held cup's opening), a position in the bottle's
frame where it was at the start, and an axis in a cone."""

from __future__ import annotations

import numpy as np

from stratgraph_cli.model.constraints import Quantity, RegionKind
from stratgraph_cli.regions import region_from_spec
from stratgraph_cli.verify.robot_checks import collision_sweep
from stratgraph_cli.verify.robot_values import RobotConstraints
from stratgraph_cli.world.phases import full_configurations


def _expected(scene, c, q: np.ndarray) -> float:
    """The signed distance of constraint ``c`` at ``q``, from the scene's frame poses."""
    subject = scene.bindings.get(c.obj.subject, c.obj.subject)
    ref = c.region.frame
    at = scene.start if ref.start else q  # `at start(X)`: X's frame at the scene's start configuration
    frame = (ref.offset.matrix() if ref.is_world else
             scene.frame_pose(scene.bindings.get(ref.subject, ref.subject), ref.frame, at) @ ref.offset.matrix())
    obj = scene.frame_pose(subject, c.obj.frame, q)
    if c.obj.quantity is Quantity.POSITION:
        value = frame[:3, :3].T @ (obj[:3, 3] - frame[:3, 3])
    else:
        axis = np.asarray(scene.object(subject).type.axis, dtype=float)
        value = frame[:3, :3].T @ (obj[:3, :3] @ (axis / np.linalg.norm(axis)))
    return float(region_from_spec(c.region, c.obj.quantity).distance(value[None, :])[0])


def test_positions_and_cone_axes_match_the_scenes_kinematics(planned, tdcsp, robot, scene):
    grid = np.linspace(planned.times[0], planned.times[-1], 25)
    configs = full_configurations(robot, scene.start, planned.joint_names, planned.times, planned.positions, grid, "t")
    compiled = RobotConstraints(tdcsp, robot, scene)
    _, tracks = collision_sweep(scene.collision_world(), configs, compiled.frames)
    traces = compiled.traces(grid, configs, tracks)
    kinds = set()
    for trace in traces:
        c = trace.constraint
        if c.obj.quantity is Quantity.POSITION or (c.obj.quantity is Quantity.ORIENTATION
                                                   and c.region.kind is RegionKind.CONE):
            ref = c.region.frame
            kinds.add((c.obj.quantity, "world" if ref.is_world else "start" if ref.start else "moving"))
            expected = [_expected(scene, c, q) for q in configs]
            assert np.allclose(trace.distance, expected, atol=1e-9), str(c)
    # a position in a moving frame, a position and an axis at start(bottle) (motion 5's
    # target), an axis in the world
    assert {(Quantity.POSITION, "moving"), (Quantity.POSITION, "start"), (Quantity.ORIENTATION, "start"),
            (Quantity.ORIENTATION, "world")} <= kinds
