"""The engine's one-call entry points: :func:`solve` (decide, then optionally the
feasible domains) and :func:`check_tdcsp` (the same on a TDCSP's temporal part).

Callers that need only one half call it directly: :func:`stratgraph_cli.temporal.decision.decide`
(consistency, assignment, core) or :func:`stratgraph_cli.temporal.tightening.tighten`
(feasible values); neither pays for the other.
"""

from __future__ import annotations

import time as _time
from dataclasses import replace
from typing import TYPE_CHECKING

from stratgraph_cli.temporal.decision import Solution, decide
from stratgraph_cli.temporal.problem import TemporalProblem

if TYPE_CHECKING:
    from stratgraph_cli.model.tdcsp import TDCSP

__all__ = ["Solution", "check_tdcsp", "solve"]

_ENGINES = {None: "auto", True: "python", False: "compiled"}


def solve(problem: TemporalProblem, timeout: float | None = None, *, domains: bool = True,
          minimise_core: bool = True, sparse: bool | None = None) -> Solution:
    """:func:`~stratgraph_cli.temporal.decision.decide` and, when consistent and ``domains``,
    each variable's feasible values (:func:`~stratgraph_cli.temporal.tightening.feasible_domains`),
    both within ``timeout`` (s). ``sparse``: True the Python search, False the compiled
    one, None chooses."""
    deadline = None if timeout is None else _time.perf_counter() + timeout
    solution = decide(problem, timeout, minimise_core=minimise_core, engine=_ENGINES[sparse])
    if not domains or solution.status != "consistent":
        return solution
    from stratgraph_cli.temporal.tightening import feasible_domains

    doms, exact = feasible_domains(problem, deadline=deadline)
    return replace(solution, domains=doms, domains_exact=exact)


def check_tdcsp(tdcsp: TDCSP, timeout: float | None = None, *, domains: bool = True) -> Solution:
    """:func:`solve` on the temporal part of a TDCSP; ``core`` indexes
    ``tdcsp.to_dict()["constraints"]`` (windows first, then arcs). ``stratgraph check``
    asks ``domains=False``: a decision only."""
    return solve(TemporalProblem.from_tdcsp(tdcsp), timeout, domains=domains)
