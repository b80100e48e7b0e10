"""A task planned with the judge as the planner's gate: what ``plan`` and ``simulate`` run."""

from __future__ import annotations

from collections.abc import Callable

from stratgraph_cli.bench import refutation
from stratgraph_cli.formats.trajectory import Trajectory
from stratgraph_cli.model.tdcsp import TDCSP
from stratgraph_cli.problem.task import Task
from stratgraph_cli.planning import PLANNERS, plan

__all__ = ["PLANNERS", "plan_task"]


def plan_task(task: Task, *, seed: int, timeout: float, planner: str = "tdcsp-rrt",
              draw_in: Callable[[TDCSP], TDCSP] | None = None, progress: Callable | None = None,
              warn: Callable[[str], None] | None = None) -> Trajectory:
    """Plan ``task`` piece by piece (its TDCSP cut at subgoals) within ``timeout`` s of wall
    time with ``planner`` (one of :data:`PLANNERS`); every path is offered to ``verify``
    before it is accepted (the gate).

    ``draw_in`` changes the TDCSP and each piece before planning (``simulate`` draws the
    regions in by its margins). Raises ``PlanningFailed`` with its reason when no plan is
    found in time.
    """
    tdcsp, pieces = task.tdcsp, task.pieces
    if draw_in is not None:
        tdcsp, pieces = draw_in(tdcsp), [draw_in(p) for p in pieces]
    return plan(tdcsp, task.robot, task.scene, seed=seed, timeout=timeout, planner=planner, pieces=pieces,
                progress=progress, gate=refutation, warn=warn)
