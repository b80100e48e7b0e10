"""The OMPL peer's formulation: thin regions are equalities with exact gradients, regions
with volume stay dead zones, and both OMPL variants plan a generated slab problem on it."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning.space import PlanningSpace
from stratgraph_cli.peers.ompl_formulation import AxisRows, PlaneRows, RotationRows, formulate, onto_equalities

STRATEGY = """
strategy Thin() {
    start s
    target t { H1.r in Sphere(r0 = 0 mm, r1 = 20 mm) at world * Pose(xyz = [383 mm, 262 mm, 403 mm], rpy = [0 deg, 0 deg, 0 deg]) }
    s -> t [0 s, 30 s] {
        H1.r in Cube(r = [350 mm, 500 mm, 1 mm]) at world * Pose(xyz = [450 mm, 0 mm, 403 mm], rpy = [10 deg, 0 deg, 20 deg])
        H1.q in Cone(a0 = 0 deg, a1 = 3 deg, h = 1) at world * Pose(xyz = [0 mm, 0 mm, 0 mm], rpy = [180 deg, 0 deg, 0 deg])
        H1.q in Cube(r = [2 deg, 2 deg, 2 deg]) at world * Pose(xyz = [0 mm, 0 mm, 0 mm], rpy = [180 deg, 0 deg, 0 deg])
        H1.r in Cube(r = [250 mm, 350 mm, 200 mm]) at world * Pose(xyz = [450 mm, 0 mm, 450 mm], rpy = [0 deg, 0 deg, 0 deg])
        H1.q in Cone(a0 = 0 deg, a1 = 30 deg, h = 1) at world * Pose(xyz = [0 mm, 0 mm, 0 mm], rpy = [180 deg, 0 deg, 0 deg])
    }
}
"""


@pytest.fixture(scope="module")
def problem():
    """(the planner's space, the path constraints' evaluators) of STRATEGY in the panda suite's scene."""
    from stratgraph_cli.resources import scenes_dir

    task = Task.create(Strategy.from_text(STRATEGY, "thin.sg"), "panda", scenes_dir() / "panda_constrained.yaml")
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    arc = next(a for a in task.tdcsp.arcs if a.node is None)
    return space, tuple(space.compile(c) for c in arc.constraints)


def test_thin_regions_become_equalities_and_regions_with_volume_do_not(problem):
    form = formulate(problem[1])
    assert [type(r) for r in form.equalities] == [PlaneRows, AxisRows, RotationRows]
    assert form.codimension == 1 + 2 + 3
    assert len(form.volumes) == 2  # the 0.5 m box and the 30 deg cone
    assert form.checked("atlas") == form.thin + form.volumes and form.checked("projected") == form.thin


def test_equality_gradients_match_finite_differences(problem):
    space, evaluators = problem
    kin = space.kin
    rng = np.random.default_rng(1)
    for row in formulate(evaluators).equalities:
        for _ in range(3):
            q = rng.uniform(space.lower, space.upper)
            kin.update(q, jacobians=True)
            analytic, base = row.gradients(kin), np.array(row.values(kin))
            numeric = np.empty_like(analytic)
            for k in range(len(q)):
                step = q.copy()
                step[k] += 1e-7
                kin.update(step)
                numeric[:, k] = (np.array(row.values(kin)) - base) / 1e-7
            assert np.allclose(analytic, numeric, atol=1e-5), type(row).__name__


def test_onto_equalities_lands_on_the_plane_and_keeps_the_box(problem):
    space, evaluators = problem
    plane_and_box = formulate((evaluators[0], evaluators[3]))
    kin = space.kin
    q = onto_equalities(kin, plane_and_box, space.start + 0.05, space.lower, space.upper)
    assert q is not None
    kin.update(q)
    assert abs(plane_and_box.equalities[0].values(kin)[0]) <= 1e-6
    assert evaluators[3].distance(kin) <= 0.0
    assert math.isclose(kin.placement(evaluators[0].obj).translation @ plane_and_box.equalities[0].normals[0],
                        plane_and_box.equalities[0].centre @ plane_and_box.equalities[0].normals[0], abs_tol=1e-6)


@pytest.mark.parametrize("variant", ["projected", "atlas"])
def test_both_variants_plan_a_generated_slab_problem_on_the_plane(tmp_path, variant):
    pytest.importorskip("ompl")
    from stratgraph_cli.bench.generate import generate_problem
    from stratgraph_cli.bench.runs import load_task
    from stratgraph_cli.peers.ompl import _Peer, require_ompl, single_arc

    problem = generate_problem("slab", 0, tmp_path)
    task = load_task(str(problem.strategy_file), problem.name, problem.robot, str(problem.scene_file))
    ob, og, _ = require_ompl()
    peer = _Peer(task, 0, ob, og, None, variant)
    path, goal = single_arc(task.pieces[0])
    evaluators = peer._plannable(path)
    deadline = time.monotonic() + 60
    target = peer.goal(peer.space.start, peer._plannable(path + goal), deadline)
    states = peer.plan_piece(peer.space.start, evaluators, target, deadline)
    plane = formulate(evaluators).equalities[0]
    for q in states:
        peer.space.kin.update(q)
        assert abs(plane.values(peer.space.kin)[0]) <= 2e-4  # OMPL's tolerance 1e-4 m, on the centre plane
        assert not peer.space.in_collision(q)


def test_ompl_paths_are_interpolated_and_held_to_the_planners_check(tmp_path):
    # like for like: a solved OMPL path, interpolated on the manifold as OMPL's demos do,
    # goes through TDCSP-RRT's own check at the judge's resolution (outside OMPL's time);
    # a path whose straight motion between two states leaves the slab fails it
    pytest.importorskip("ompl")
    from stratgraph_cli.bench.generate import generate_problem
    from stratgraph_cli.bench.runs import load_task
    from stratgraph_cli.peers.ompl import check_paths, run_variant, single_arc
    from stratgraph_cli.planning.protocol import Job

    problem = generate_problem("slab", 0, tmp_path)
    task = load_task(str(problem.strategy_file), problem.name, problem.robot, str(problem.scene_file))
    job = Job("slab-0", "ompl", 0, 60.0, str(problem.strategy_file), problem.name, problem.robot,
              str(problem.scene_file))
    result = run_variant(job, task, "atlas", 1.0)
    assert result.solved and result.check_fault is not None and result.check_cpu > 0.0
    from stratgraph_cli.peers.ompl import _Peer, require_ompl

    ob, og, _ = require_ompl()
    peer = _Peer(task, 0, ob, og, 1.0, "atlas", interpolate=True)
    path, goal = single_arc(task.pieces[0])
    evaluators = peer._plannable(path)
    deadline = time.monotonic() + 60
    target = peer.goal(peer.space.start, peer._plannable(path + goal), deadline)
    raw = peer.plan_piece(peer.space.start, evaluators, target, deadline)
    dense = peer.interpolated[0]
    assert len(dense) >= len(raw) and np.allclose(dense[0], raw[0]) and np.allclose(dense[-1], raw[-1])
    skipped = np.array([dense[0], dense[-1]])  # one straight joint motion from start to goal
    bent = check_paths(peer.space, [(skipped, evaluators)])
    assert bent.startswith("piece 1 (2 states): ") and ("left" in bent or "collision" in bent)


def test_projected_states_in_a_box_are_within_the_judges_tolerance(tmp_path):
    # the dead zone aims a tolerance inside, so that OMPL's own tolerance on it (1e-4)
    # lands every state within the evaluator's (the judge's) tolerance of the box
    pytest.importorskip("ompl")
    from stratgraph_cli.bench.generate import generate_problem
    from stratgraph_cli.bench.runs import load_task
    from stratgraph_cli.peers.ompl import _Peer, require_ompl, single_arc

    problem = generate_problem("box", 2, tmp_path)
    task = load_task(str(problem.strategy_file), problem.name, problem.robot, str(problem.scene_file))
    ob, og, _ = require_ompl()
    peer = _Peer(task, 0, ob, og, 1.0, "projected")
    path, goal = single_arc(task.pieces[0])
    evaluators = peer._plannable(path)
    assert formulate(evaluators).volumes  # the box is a dead zone here
    deadline = time.monotonic() + 60
    target = peer.goal(peer.space.start, peer._plannable(path + goal), deadline)
    states = peer.plan_piece(peer.space.start, evaluators, target, deadline)
    worst = -math.inf
    for q in states:
        peer.space.kin.update(q)
        worst = max(worst, max(e.distance(peer.space.kin) - e.tolerance for e in evaluators))
    assert worst <= 0.0
