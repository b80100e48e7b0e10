"""On-the-spot planning: the rest of the strategy planned from the sensed state when the
conditional arc fires."""

from __future__ import annotations

import numpy as np

from stratgraph_cli.execute.replan import rest_pieces, scene_here


def test_the_pieces_from_the_fired_arc_s_target_on(force_grasp):
    task, _ = force_grasp
    rest = rest_pieces(task.pieces, "touched", 0.003, 0.1, 0.5)
    assert [p.start for p in rest] == ["touched", "grasped"]
    assert all(not p.conditions for p in rest)
    # the start node's constraints as written (the robot is where it is), the rest drawn in
    first = rest[0]
    original = next(p for p in task.pieces if p.start == "touched")
    node = [a for a in first.arcs if a.node == "touched"]
    assert node and node == [a for a in original.arcs if a.node == "touched"]
    assert [a for a in first.arcs if a.node is None] != [a for a in original.arcs if a.node is None]
    assert rest_pieces(task.pieces, "nowhere", 0.003, 0.1, 0.5) is None


def test_the_scene_starts_where_the_robot_is_with_the_objects_where_they_are_sensed(force_grasp):
    task, _ = force_grasp
    q = task.scene.start.copy()
    q[0] += 0.1
    box = task.scene.objects["box"].pose.matrix()
    box[0, 3] += 0.01
    here = scene_here(task.scene, q, {"box": box})
    np.testing.assert_allclose(here.start, q)
    np.testing.assert_allclose(here.objects["box"].pose.matrix(), box, atol=1e-9)
    assert here.objects["table"] == task.scene.objects["table"]


def test_a_fired_arc_plans_the_rest_from_the_sensed_state(force_grasp):
    from stratgraph_cli.execute import execute

    task, trajectory = force_grasp
    run = execute(task, trajectory, replan=True)
    kinds = [(e.kind, e.node) for e in run.events]
    fired = kinds.index(("fire", "descending"))
    assert kinds[fired + 1] == ("replanned", "touched"), run.events[fired + 1]
    grasped = next(e for e in run.events if e.kind == "enter" and e.node == "grasped")
    assert "planned at touched from the sensed state" in grasped.detail
