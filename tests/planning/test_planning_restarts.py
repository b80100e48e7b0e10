"""A search that has found nothing after ``Options.restart_iterations`` iterations is begun
afresh (new trees, the random stream going on), with twice the budget each time: runs
whose trees wander off (a forward tree of 20,000 nodes that never meets the goal's)
get another chance instead of the rest of the timeout. Counted in iterations, so a seed
still gives one plan."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import stratgraph_cli.planning.planner as planner_module
from stratgraph_cli.pipeline import Strategy, Task
from stratgraph_cli.planning import Options, plan
from stratgraph_cli.verify import verify_trajectory

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _task() -> Task:
    return Task.create(Strategy.load(EXAMPLES / "experiments" / "panda_constrained.sg", "PandaPlane", check_time=True),
                       None, EXAMPLES / "scenes" / "panda_constrained.yaml")


def _searches(monkeypatch) -> list[int]:
    """The iteration budget of every search begun."""
    budgets: list[int] = []

    class Recorded(planner_module.TDCSPRRT):
        def solve(self, *args, max_iterations=None, **kwargs):
            budgets.append(max_iterations)
            return super().solve(*args, max_iterations=max_iterations, **kwargs)

    monkeypatch.setattr(planner_module, "TDCSPRRT", Recorded)
    return budgets


def test_a_search_that_finds_nothing_in_its_budget_is_begun_afresh_with_twice_the_budget(monkeypatch):
    task = _task()
    budgets = _searches(monkeypatch)
    trajectory = plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=60, pieces=task.pieces,
                      options=Options(restart_iterations=4))
    assert len(budgets) > 2  # the slab takes hundreds of iterations: 4, 8, 16, ... before one finds it
    assert budgets[:3] == [4, 8, 16]
    assert verify_trajectory(trajectory, task.tdcsp, task.robot, task.scene).consistent


def test_restarts_keep_a_seed_reproducible():
    task = _task()
    first, second = (plan(task.tdcsp, task.robot, task.scene, seed=3, timeout=60, pieces=task.pieces,
                          options=Options(restart_iterations=4)) for _ in range(2))
    assert np.array_equal(first.times, second.times) and np.array_equal(first.positions, second.positions)


def test_without_restarts_one_search_runs_to_the_end(monkeypatch):
    task = _task()
    budgets = _searches(monkeypatch)
    plan(task.tdcsp, task.robot, task.scene, seed=0, timeout=60, pieces=task.pieces,
         options=Options(restart_iterations=None))
    assert budgets[0] is None
