"""The planner's motion bounds hold: a constraint's distance changes along a straight
joint segment by no more than its ChangeBound — for a point in a region carried by the
other arm (both frames move), a direction in a cone, a point in a fixed region — and the
bound is finite for those, so the path check certifies them instead of stepping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stratgraph_cli import resources
from stratgraph_cli.pipeline import Task
from stratgraph_cli.pipeline import Strategy
from stratgraph_cli.planning.evaluation import DirectionConeEvaluator, PositionEvaluator, RotationCubeEvaluator
from stratgraph_cli.planning.levers import ChangeBound
from stratgraph_cli.planning.space import PlanningSpace


@pytest.fixture(scope="module")
def pour_in():
    task = Task.create(resources.strategies_dir() / "pour_in.sg", "kuka-schunk")
    return PlanningSpace(task.tdcsp, task.robot, task.scene), task


@pytest.fixture(scope="module")
def parallel_to_the_axes():
    """Row D2.1: the hand's rotation vector in a cube (orientation fixed) past a point."""
    strategy = Strategy.load(resources.strategies_dir() / "d2_bypass.sg", "D2_1")
    task = Task.create(strategy, "kuka-schunk", resources.scenes_dir() / "d2_table.yaml")
    return PlanningSpace(task.tdcsp, task.robot, task.scene), task


def _evaluators(space, task):
    return [e for s in space.compile_arcs(task.tdcsp).values() for e in s.evaluators]


def test_the_pour_in_has_bounded_constraints_on_moving_frames(pour_in):
    space, task = pour_in
    kinds = {(type(e).__name__, e.region_frame.moves) for e in _evaluators(space, task)
             if isinstance(e, (PositionEvaluator, DirectionConeEvaluator))}
    assert ("PositionEvaluator", True) in kinds  # the bottle over the cup the other hand holds
    for e in _evaluators(space, task):
        if isinstance(e, (PositionEvaluator, DirectionConeEvaluator)):
            assert math.isfinite(ChangeBound(space, e)(np.full(len(space.active_q), 0.01), 0.3, 0.3))


@pytest.mark.parametrize("problem", ["pour_in", "parallel_to_the_axes"])
def test_no_distance_changes_more_than_its_bound_along_a_segment(problem, request):
    space, task = request.getfixturevalue(problem)
    kin = space.kin
    rng = np.random.default_rng(7)
    bounds = [(e, ChangeBound(space, e)) for e in _evaluators(space, task)]
    checked = 0
    for _ in range(60):
        a = space.random_configuration(rng)
        b = np.clip(a + rng.normal(0.0, 0.15, a.shape), space.lower, space.upper)
        kin.update(a)
        start = [(e.distance(kin), bound.spread(kin)) for e, bound in bounds]
        kin.update(b)
        end = [bound.spread(kin) for _, bound in bounds]
        for s in np.linspace(0.0, 1.0, 41)[1:]:
            kin.update(a + (b - a) * s)
            for (e, bound), (d_a, spread_a), spread_b in zip(bounds, start, end):
                if bound.bounded:
                    assert abs(e.distance(kin) - d_a) <= bound(np.abs(b - a), spread_a, spread_b) + 1e-9, e
                    checked += 1
    assert checked > 1000


def test_a_point_moves_in_its_moving_region_frame_by_no_more_than_the_bound(pour_in):
    space, task = pour_in
    kin = space.kin
    rng = np.random.default_rng(11)
    moving = [e for e in _evaluators(space, task) if isinstance(e, PositionEvaluator) and e.region_frame.moves]

    def local(e):  # the constrained point in the region's frame (m)
        return kin.placement(e.region_frame).actInv(kin.placement(e.obj).translation)

    worst = 0.0
    for _ in range(60):
        a = space.random_configuration(rng)
        b = np.clip(a + rng.normal(0.0, 0.15, a.shape), space.lower, space.upper)
        for e in moving:
            bound = ChangeBound(space, e)
            kin.update(b)
            spread_b = bound.spread(kin)
            kin.update(a)
            start, spread_a = local(e), bound.spread(kin)
            limit = bound(np.abs(b - a), spread_a, spread_b)
            for s in np.linspace(0.0, 1.0, 21)[1:]:
                kin.update(a + (b - a) * s)
                moved = float(np.linalg.norm(local(e) - start))
                assert moved <= limit + 1e-9, e
                worst = max(worst, moved / limit)
    assert worst > 0.2  # the bound is not vacuous: some segment moves the point a good part of it


def test_a_rotation_vector_is_bounded_away_from_a_half_turn(parallel_to_the_axes):
    space, task = parallel_to_the_axes
    cube = next(e for e in _evaluators(space, task) if isinstance(e, RotationCubeEvaluator))
    bound = ChangeBound(space, cube)
    step = np.full(len(space.active_q), 0.01)
    assert math.isfinite(bound(step, 0.1, 0.1))
    assert bound(step, 0.1, 0.1) >= float(step @ bound._point_only)  # (φ/2)/sin(φ/2) ≥ 1
    assert bound(step, 3.13, 3.14) == math.inf  # the rotation vector may jump at π


_CONVEX = """
strategy Convex() {{
    start s
    target t
    s -> t [0 s, 30 s] {{
        H1.r in Cube(r = [200 mm, 150 mm, 30 mm]) at world * Pose(xyz = [400 mm, 0 mm, 400 mm], rpy = [10 deg, 20 deg, 0 deg])
        H1.r in Sphere(r0 = 0 mm, r1 = 250 mm) at world * Pose(xyz = [400 mm, 100 mm, 300 mm], rpy = [0 deg, 0 deg, 0 deg])
        H1.r in Cylinder(r0 = 0 mm, r1 = 200 mm, h = 300 mm) at world * Pose(xyz = [300 mm, 0 mm, 200 mm], rpy = [0 deg, 0 deg, 0 deg])
        H1.q in Cone(a0 = 0 deg, a1 = {opening} deg, h = 1) at world * Pose(xyz = [0 mm, 0 mm, 0 mm], rpy = [180 deg, 0 deg, 0 deg])
    }}
}}
"""


@pytest.mark.parametrize("robot, opening", [("panda", 40), ("ur5-barrett", 5), ("kuka-schunk", 80)])
def test_no_distance_rises_above_its_larger_end_by_more_than_its_bow(robot, opening, tmp_path):
    # the second-order bound of a convex region or a narrow cone in a fixed frame: along a
    # straight joint segment the distance is at most max(d_a, d_b) + bow; it must also be
    # finite and much tighter than the first-order bound on short segments
    source = tmp_path / "convex.sg"
    source.write_text(_CONVEX.format(opening=opening))
    task = Task.create(Strategy.load(source, "Convex"), robot)
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    kin = space.kin
    bounds = [(e, ChangeBound(space, e)) for e in _evaluators(space, task)]
    assert len(bounds) == 4
    rng = np.random.default_rng(3)
    worst, tighter, checked = 0.0, 0, 0
    for _ in range(80):
        a = space.random_configuration(rng)
        b = np.clip(a + rng.normal(0.0, rng.choice([0.02, 0.1, 0.4]), a.shape), space.lower, space.upper)
        dq = np.abs(b - a)
        kin.update(a)
        ends_a = [e.distance(kin) for e, _ in bounds]
        kin.update(b)
        ends_b = [e.distance(kin) for e, _ in bounds]
        path = [a + (b - a) * s for s in np.linspace(0.0, 1.0, 201)[1:-1]]
        for k, (e, bound) in enumerate(bounds):
            top = max(ends_a[k], ends_b[k])
            bow = bound.bow(dq, top)
            if not math.isfinite(bow):
                continue
            highest = -math.inf
            for q in path:
                kin.update(q)
                highest = max(highest, e.distance(kin))
            assert highest <= top + bow + 1e-9, (e, highest - top, bow)
            worst = max(worst, (highest - top) / bow if bow > 0 else 0.0)
            tighter += bow < 0.5 * bound(dq)
            checked += 1
    assert checked > 200
    assert tighter > checked // 2  # second order: tighter than the first-order bound on most segments
    assert worst > 0.01  # and not vacuous


def test_a_shell_or_a_wide_cone_has_no_bow(tmp_path):
    source = tmp_path / "shell.sg"
    source.write_text(_CONVEX.format(opening=120).replace("r0 = 0 mm, r1 = 250 mm", "r0 = 50 mm, r1 = 250 mm"))
    task = Task.create(Strategy.load(source, "Convex"), "panda")
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    bows = {type(e.region).__name__: ChangeBound(space, e).bow(np.full(len(space.active_q), 0.01), -0.1)
            for e in _evaluators(space, task)}
    assert math.isinf(bows["Sphere"]) and math.isinf(bows["DirectionCone"])
    assert math.isfinite(bows["Cube"]) and math.isfinite(bows["Cylinder"])
