"""Pieces are planned one after the other, each from where the previous one ended; a piece
that finds nothing within its iteration budget sends the planner back to plan earlier
pieces again (§VII's linearisation with backtracking). Budgets count iterations, not
seconds, so a seed still gives one plan."""

from __future__ import annotations

import numpy as np
import pytest

import stratgraph_cli.planning.planner as planner_module
from stratgraph_cli import resources
from stratgraph_cli.errors import PlanningFailed
from stratgraph_cli.world.scene import default_scene, load_scene
from stratgraph_cli.lang.compiler import compile_file
from stratgraph_cli.model.expand import expand
from stratgraph_cli.model.lower import lower
from stratgraph_cli.planning import Options, plan, planning_pieces
from stratgraph_cli.bench.judge import refutation
from stratgraph_cli.world import load_robot
from stratgraph_cli.verify import verify_trajectory


@pytest.fixture(scope="module")
def pour_in():
    result = compile_file(resources.strategies_dir() / "pour_in.sg")
    graph = expand(result.strategies["PourIn"], result.available)
    robot = load_robot("kuka-schunk")
    return lower(graph), planning_pieces(graph), robot, load_scene(default_scene(robot), robot)


def _planned_pieces(monkeypatch) -> list[tuple[str, bool]]:
    """Record (piece, found) of every piece the planner plans."""
    calls: list[tuple[str, bool]] = []
    original = planner_module._plan_piece

    def recording(piece, *args, **kwargs):
        try:
            result = original(piece, *args, **kwargs)
        except PlanningFailed:
            calls.append((piece.strategy, False))
            raise
        calls.append((piece.strategy, True))
        return result

    monkeypatch.setattr(planner_module, "_plan_piece", recording)
    return calls


def test_a_piece_out_of_budget_sends_the_planner_back_and_the_plan_still_verifies(pour_in, monkeypatch):
    tdcsp, pieces, robot, scene = pour_in
    calls = _planned_pieces(monkeypatch)
    # pieces need more now and then (seed 6: 2 of 10 run out). With 5 iterations a piece whose
    # goal projections stall (Options.goal_stall) almost never ends: ~1000 pieces planned, 100 s.
    options = Options(backtrack_iterations=20)
    trajectory = plan(tdcsp, robot, scene, seed=6, timeout=120, pieces=pieces, options=options, gate=refutation)
    failed = [k for k, (_, found) in enumerate(calls) if not found]
    assert failed, "the budget never ran out: the test no longer exercises backtracking"
    for k in failed:  # after a failure, an earlier piece is planned again
        names = [p.strategy for p in pieces]
        assert names.index(calls[k + 1][0]) < names.index(calls[k][0])
    # the trajectory is made of each piece's last plan: all found, in piece order
    last = {name: k for k, (name, _) in enumerate(calls)}
    assert all(calls[last[p.strategy]][1] for p in pieces)
    assert [last[p.strategy] for p in pieces] == sorted(last[p.strategy] for p in pieces)
    assert verify_trajectory(trajectory, tdcsp, robot, scene).consistent


def test_backtracking_is_reproducible(pour_in):
    tdcsp, pieces, robot, scene = pour_in
    options = Options(backtrack_iterations=20)
    first = plan(tdcsp, robot, scene, seed=5, timeout=120, pieces=pieces, options=options, gate=refutation)
    second = plan(tdcsp, robot, scene, seed=5, timeout=120, pieces=pieces, options=options, gate=refutation)
    assert np.array_equal(first.times, second.times)
    assert np.array_equal(first.positions, second.positions)


def test_when_the_deadline_passes_the_furthest_piece_reached_is_blamed(pour_in, monkeypatch):
    tdcsp, pieces, robot, scene = pour_in
    calls = _planned_pieces(monkeypatch)
    with pytest.raises(PlanningFailed) as failure:
        plan(tdcsp, robot, scene, seed=0, timeout=3, pieces=pieces, options=Options(backtrack_iterations=0), gate=refutation)
    furthest = max(([p.strategy for p in pieces].index(name) for name, _ in calls))
    assert pieces[furthest].strategy in str(failure.value)


def test_a_piece_the_deadline_ends_says_so_though_it_had_an_iteration_budget(pour_in):
    # a piece after the first searches within an iteration budget; when the deadline
    # ends it first, the failure is the timeout's, not the budget's
    import time

    from stratgraph_cli.planning.planner import _plan_piece
    from stratgraph_cli.planning.protocol import failure_kind
    from stratgraph_cli.planning.space import PlanningSpace

    tdcsp, pieces, robot, scene = pour_in
    space = PlanningSpace(tdcsp, robot, scene)
    for deadline, said, kind in ((time.monotonic(), "within the timeout", None),
                                 (time.monotonic() + 60, "within the iteration budget", "iteration-budget")):
        with pytest.raises(PlanningFailed) as failure:
            _plan_piece(pieces[0], space, space.start.copy(), 0.0, np.random.default_rng(0), deadline, Options(), False,
                        None, None, max_iterations=1)
        assert said in str(failure.value), str(failure.value)
        assert (failure_kind(failure.value) == "iteration-budget") == (kind is not None)
