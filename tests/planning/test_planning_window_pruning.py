"""A tree never keeps a node later than its far end may be, nor a goal root out of reach
in time (rrt.TDCSPRRT._latest): on the generated two-arc-1164 (a slab to a via within
[0.32 s, 2.32 s]) most of both trees were such nodes and the search ran out its 10 s
(OMPL, which ignores the window, solved it); with them dropped it is found in ~900
iterations."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning.options import Options
from stratgraph_cli.planning.rrt import TDCSPRRT
from stratgraph_cli.planning.space import PlanningSpace

DATA = Path(__file__).parent / "data" / "two_arc_1164"


def _search(seed: int, iterations: int):
    task = Task.create(Strategy.load(DATA / "problem.sg", "TwoArc1164"), "panda", DATA / "scene.yaml")
    piece = task.pieces[0]  # s -> m1: the slab within the window
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    search = TDCSPRRT(piece, space, np.random.default_rng(seed), Options())
    found = search.solve(space.start.copy(), 0.0, time.monotonic() + 600.0, max_iterations=iterations)
    return search, space, piece, found


def test_no_node_is_later_than_its_trees_far_end_may_be():
    search, space, piece, found = _search(1, 300)
    forward, backward = search.trees
    late_f = max(forward.timeline.value(n.restrictions, piece.target).hi for n in forward.nodes)
    assert all(n.time <= late_f for n in forward.nodes)
    assert all(n.time <= backward.timeline.value(n.restrictions, piece.start).hi for n in backward.nodes)
    start = forward.nodes[0].q
    for r in backward.roots:
        latest = backward.timeline.value(backward.nodes[r].restrictions, piece.start).hi
        assert space.motion_time(start, backward.nodes[r].q) <= latest
    assert search.stats.late > 0  # the bound did drop extensions: the window is tight here


def test_the_window_bound_two_arc_is_solved_within_an_iteration_budget():
    for seed in (1164, 2):
        search, _, _, found = _search(seed, 3000)
        assert found is not None, (seed, search.stats)
        times, _, assignment = found
        assert 0.32 <= assignment["m1"] <= 2.32
