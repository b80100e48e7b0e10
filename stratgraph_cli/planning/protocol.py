"""What one planning run is, for every planner and whatever executes it.

A :class:`Job` names a run (experiment, planner, seed, time limit and the task's
files); a :class:`Planner` turns a job and its :class:`~stratgraph_cli.pipeline.Task`
into a :class:`RunResult`; an :class:`Executor` runs a function on many jobs (a local
process pool, a cluster). TDCSP-RRT, the plain RRT and the peers (OMPL) implement
:class:`Planner`; the bench and the execution of plans use :class:`Executor`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any, Protocol

from stratgraph_cli.errors import PlanningFailed

if TYPE_CHECKING:
    from stratgraph_cli.problem import Task


@dataclass(frozen=True)
class Job:
    """One run to do: plan ``strategy`` on ``robot`` in ``scene`` with ``planner`` and ``seed``."""

    experiment: str
    planner: str
    seed: int
    timeout: float  #: s
    strategy_file: str
    strategy_name: str | None
    robot: str
    scene: str
    ompl_range: float | None = None  #: RRTConnect range (rad) of the OMPL peer; None: OMPL's
    #: True: planned as ``plan`` plans, with verify as the planner's gate (a refuted path is
    #: searched again); False: with the planner's own checks only (the bench's runs)
    gated: bool = False


#: Why a plan failed (:attr:`RunResult.failure`, :attr:`SearchFailed.kind`), with what each means.
FAILURES = {
    "no-start-projection": "the start state violates the constraints of the arcs leaving the start",
    "no-goal-projection": "no collision-free configuration satisfying the target's constraints was found",
    "tree-stalled": "the trees stopped growing (every extension failed to project, collided or emptied "
                    "its restrictions) in the last half of the search",
    "connect-timeout": "the trees kept growing but did not connect within the timeout",
    "time-window-infeasible": "the start's time window is empty, or every path found had no node times "
                              "meeting the temporal constraints",
    "path-refuted": "paths were found, but none passed the check at the judge's resolution or the gate",
    "check-timeout": "a path was found, but the timeout passed while it was shortcut and checked at the "
                     "judge's resolution",
    "iteration-budget": "a piece after the first ran out of its iterations and backtracking did not help",
    "pick-up-out-of-reach": "a piece that picks an object up starts with the hand too far from it (the "
                            "earlier pieces, planned again, did not end nearer)",
}


class SearchFailed(PlanningFailed):
    """A plan failed for the reason ``kind`` (a key of :data:`FAILURES`). ``named``, when
    given, builds the same failure with what collided named (a pass over every collision
    pair per kept configuration): called only for the failure a plan ends with, not for
    those backtracking recovers from."""

    def __init__(self, message: str, reason: str | None, kind: str,
                 named: Callable[[], SearchFailed] | None = None) -> None:
        super().__init__(message, reason=reason)
        self.kind = kind
        self.named = named


def final_failure(exc: PlanningFailed) -> PlanningFailed:
    """The failure a plan ends with, as it is shown: with what collided named, where known."""
    named = getattr(exc, "named", None)
    return named() if named is not None else exc


def failure_kind(exc: PlanningFailed) -> str | None:
    """The :data:`FAILURES` key of a failed plan (None: failed before the search, bad input)."""
    return getattr(exc, "kind", None)


@dataclass
class RunResult:
    """What one run gave. ``time`` is the planner's wall time (s), up to the failure when
    not solved; ``cpu_time`` the CPU time (s) the run used (robust to a loaded machine); ``verified`` is None when the run was not verified (not solved, or a
    peer's untimed path); ``status`` is ``ok``, ``failed`` (the planner's reason), ``input`` (bad input) or
    ``crash`` (an unexpected exception: a bug)."""

    experiment: str
    planner: str
    seed: int
    time: float
    iterations: int
    solved: bool
    verified: bool | None
    reason: str
    status: str = "ok"
    cpu_time: float | None = None  #: s of CPU used by the worker process for the run
    nodes: int | None = None  #: tree nodes of the searches that gave the path (None: not solved)
    path_length: float | None = None  #: rad, joint-space length of the trajectory (None: not solved)
    failure: str | None = None  #: why not solved, a key of :data:`FAILURES` (None: solved, or failed before the search)
    #: a peer's solved path held to the planner's own check at the judge's resolution
    #: (:class:`~stratgraph_cli.planning.path_check.PathCheck`): its fault, "" when it passed, None: not checked
    check_fault: str | None = None
    check_cpu: float | None = None  #: s of CPU that check took (not in ``cpu_time``)

    @property
    def success(self) -> bool:
        """Solved, and not refuted by verification."""
        return self.solved and self.verified is not False

    def to_dict(self) -> dict:
        return asdict(self)


class Planner(Protocol):
    """Plans ``task`` as ``job`` says (seed, time limit); never raises for a failed plan."""

    def __call__(self, job: Job, task: "Task") -> RunResult:
        """The run's result."""


class Executor(Protocol):
    """Runs ``fn(job)`` for every job; calls ``on_result(index, result)`` as each one
    finishes (completion order) and returns the results in job order."""

    def run(self, fn: Callable[[Any], Any], jobs: Sequence[Any],
            on_result: Callable[[int, Any], None] | None = None) -> list[Any]:
        """The results of ``fn`` on every job, in job order."""
