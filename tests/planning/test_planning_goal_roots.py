"""The backward tree keeps receiving goal roots as the search goes on (one more allowed
every ``Options.root_every`` iterations): with a fixed set, a search whose roots all lie
where the start cannot reach is doomed however long it runs. On the generated cone-1135
(ur5-barrett, the hand's axis within 2.3° of its start, 0.25-0.6 m to go) seed 1135's
first 8 roots all lie on other IK branches than the start's (the witness's end is on
the start's), and the search ran out its 10 s; with more roots it is found in a few
hundred iterations."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning.options import Options
from stratgraph_cli.planning.projection import NEWTON_ITERATIONS, Projector
from stratgraph_cli.planning.rrt import TDCSPRRT
from stratgraph_cli.planning.space import PlanningSpace

DATA = Path(__file__).parent / "data" / "cone_1135"


def _search(options: Options, iterations: int):
    task = Task.create(Strategy.load(DATA / "problem.sg", "Cone1135"), "ur5-barrett", DATA / "scene.yaml")
    space = PlanningSpace(task.tdcsp, task.robot, task.scene)
    search = TDCSPRRT(task.pieces[0], space, np.random.default_rng(1135), options)
    found = search.solve(space.start.copy(), 0.0, time.monotonic() + 600.0, max_iterations=iterations)
    return search, found


# the roots of seed 1135 as they were drawn when the story above was found: goal
# projections running Newton's whole budget (``goal_stall=False``), none in collision
# pushed out of it (``goal_separation=False``), draw them
def test_with_a_fixed_set_of_roots_the_search_does_not_find_the_goal():
    search, found = _search(Options(root_every=10**9, goal_stall=False, goal_separation=False), 1500)
    assert found is None
    assert len(search.trees[1].roots) == Options().goal_roots


def test_more_roots_as_the_search_goes_on_find_it():
    search, found = _search(Options(goal_stall=False, goal_separation=False), 1500)
    assert found is not None, search.stats
    assert len(search.trees[1].roots) > Options().goal_roots  # found from a root added later


def test_goal_projections_that_stall_give_up_before_newtons_budget(monkeypatch):
    """A goal sample's projection gives up once its error stops falling (a goal set
    Newton rarely reaches from a random sample: more samples instead of 40 iterations
    each); the search still finds its roots and the goal."""
    gave_up: list[int] = []
    project = Projector.project

    def watched(self, q, evaluators, within=None, iterations=NEWTON_ITERATIONS, stall=False):
        before = self.iterations
        out = project(self, q, evaluators, within, iterations, stall)
        if stall and out is None:
            gave_up.append(self.iterations - before)
        return out

    monkeypatch.setattr(Projector, "project", watched)
    search, found = _search(Options(), 1500)
    assert found is not None
    assert gave_up and max(gave_up) < NEWTON_ITERATIONS
    gave_up.clear()
    _search(Options(goal_stall=False), 300)
    assert not gave_up
